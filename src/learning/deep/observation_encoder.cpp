#include "yamabico_rl/learning/deep/observation_encoder.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

namespace {
const char* const kTargetNames[9] = {"visible", "cx", "cy", "width", "height", "area", "size", "lost_left", "lost_right"};
// offset, scale of the raw target measures (share-of-image units; centre x and y to [-1, 1])
const float kTargetOffset[9] = {0, 0.5f, 0.5f, 0, 0, 0, 0, 0, 0};
const float kTargetScale[9] = {1, 0.5f, 0.5f, 1, 1, 1, 1, 1, 1};

std::string lagName(int lag) { return lag == 0 ? "@t" : "@t-" + std::to_string(lag); }
}  // namespace

std::string layoutDifference(const ObservationLayout& model, const ObservationLayout& perception) {
  const int n = std::min(model.size(), perception.size());
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (model.names[k] != perception.names[k]) {
      return "input " + std::to_string(i) + ": the model has '" + model.names[k] + "', the perception '" +
             perception.names[k] + "'";
    }
    if (model.offset[k] != perception.offset[k] || model.scale[k] != perception.scale[k]) {
      std::ostringstream os;
      os << "input " << i << " '" << model.names[k] << "': the model normalises it as (x - " << model.offset[k]
         << ") / " << model.scale[k] << ", the perception as (x - " << perception.offset[k] << ") / "
         << perception.scale[k];
      return os.str();
    }
  }
  if (model.size() != perception.size()) {
    return "the model has " + std::to_string(model.size()) + " inputs, the perception " +
           std::to_string(perception.size());
  }
  return "";
}

ObservationEncoder::ObservationEncoder(const ObservationConfig& c, double max_range, int decision_limit)
    : c_(c), max_range_(max_range), decision_limit_(std::max(1, decision_limit)) {
  c_.check();
  if (!(max_range_ > 0.0) || !std::isfinite(max_range_)) throw ParamError("sonar max_range must be positive");
  lags_ = c_.historyLags();
  lags_.insert(lags_.begin(), 0);
  frame_size_ = (c_.sonar ? kFrontSonars : 0) + (c_.target ? 9 : 0) + (c_.actions ? kNumActions : 0);
  ring_.resize(static_cast<size_t>(lags_.back() + 1));
  makeLayout();
  reset();
}

void ObservationEncoder::makeLayout() {
  layout_ = ObservationLayout();
  for (int lag : lags_) {
    const std::string at = lagName(lag);
    if (c_.sonar) {
      for (int i = 0; i < kFrontSonars; ++i) layout_.add("sonar_" + std::to_string(i) + at, 0.0f, static_cast<float>(max_range_));
    }
    if (c_.target) {
      for (int i = 0; i < 9; ++i) layout_.add(std::string("target_") + kTargetNames[i] + at, kTargetOffset[i], kTargetScale[i]);
    }
    if (c_.actions) {
      for (int a = 0; a < kNumActions; ++a) layout_.add(std::string("action_") + actionName(a) + at, 0.0f, 1.0f);
    }
  }
  if (c_.memory) {
    layout_.add("memory_cx", 0.5f, 0.5f);
    layout_.add("memory_size", 0.0f, 1.0f);
    layout_.add("memory_age", 0.0f, 1.0f);
    layout_.add("memory_seen", 0.0f, 1.0f);
  }
  if (c_.elapsed) layout_.add("elapsed", 0.0f, 1.0f);
  if (c_.image) {
    const char* ch = "bgr";
    for (int k = 0; k < 3; ++k) {
      for (int r = 0; r < c_.image_height; ++r) {
        for (int col = 0; col < c_.image_width; ++col) {
          layout_.add(std::string("image_") + ch[k] + "_r" + std::to_string(r) + "_c" + std::to_string(col), 0.0f, 255.0f);
        }
      }
    }
  }
}

void ObservationEncoder::reset() {
  pos_ = 0;
  filled_ = 0;
  decisions_ = 0;
  ever_seen_ = false;
  last_cx_ = 0.5f;
  last_size_ = 0.0f;
  since_seen_ = 0;
}

void ObservationEncoder::fillFrame(const SensorFrame& f, int last_action, Frame& out) {
  int k = 0;
  if (c_.sonar) {
    for (int i = 0; i < kFrontSonars; ++i) {
      double r = f.front_ranges ? f.front_ranges[i] : max_range_;
      if (std::isnan(r) || r == INFINITY) {
        r = max_range_;
        ++bad_ranges_;
      } else if (r < 0.0) {
        r = 0.0;
        ++bad_ranges_;
      } else if (r > max_range_) {
        r = max_range_;
      }
      out.v[k++] = static_cast<float>(r);
    }
  }
  if (c_.target) {
    const vision::Detection& d = f.detection;
    const bool seen = d.visible;
    out.v[k++] = seen ? 1.0f : 0.0f;
    out.v[k++] = seen ? static_cast<float>(d.cx_norm) : 0.5f;  // 0 after normalisation
    out.v[k++] = seen ? static_cast<float>(d.cy_norm) : 0.5f;
    out.v[k++] = seen ? static_cast<float>(d.bbox_norm.width) : 0.0f;
    out.v[k++] = seen ? static_cast<float>(d.bbox_norm.height) : 0.0f;
    out.v[k++] = seen ? static_cast<float>(d.area_norm) : 0.0f;
    out.v[k++] = seen ? static_cast<float>(d.size_measure) : 0.0f;
    out.v[k++] = !seen && f.vision_state == vision::kStateLostLeft ? 1.0f : 0.0f;
    out.v[k++] = !seen && f.vision_state == vision::kStateLostRight ? 1.0f : 0.0f;
  }
  if (c_.actions) {
    for (int a = 0; a < kNumActions; ++a) out.v[k++] = a == last_action ? 1.0f : 0.0f;
  }
}

void ObservationEncoder::observe(const SensorFrame& f, int last_action, float* out) {
  // the newest frame
  if (filled_ == 0) {
    Frame first;
    fillFrame(f, -1, first);
    for (Frame& r : ring_) r = first;  // stands in for the frames before the episode's start
    pos_ = 0;
  } else {
    pos_ = (pos_ + 1) % static_cast<int>(ring_.size());
    fillFrame(f, last_action, ring_[static_cast<size_t>(pos_)]);
  }
  ++filled_;
  const int n = static_cast<int>(ring_.size());
  int k = 0;
  for (int lag : lags_) {
    const Frame& fr = ring_[static_cast<size_t>(((pos_ - lag) % n + n) % n)];
    for (int i = 0; i < frame_size_; ++i, ++k) {
      out[k] = (fr.v[i] - layout_.offset[static_cast<size_t>(k)]) / layout_.scale[static_cast<size_t>(k)];
    }
  }
  // the memory of the target, updated with this frame
  if (f.detection.visible) {
    ever_seen_ = true;
    last_cx_ = static_cast<float>(f.detection.cx_norm);
    last_size_ = static_cast<float>(f.detection.size_measure);
    since_seen_ = 0;
  } else if (filled_ > 1) {
    ++since_seen_;
  }
  auto put = [&](float raw) {
    out[k] = (raw - layout_.offset[static_cast<size_t>(k)]) / layout_.scale[static_cast<size_t>(k)];
    ++k;
  };
  if (c_.memory) {
    put(ever_seen_ ? last_cx_ : 0.5f);
    put(ever_seen_ ? last_size_ : 0.0f);
    put(ever_seen_ ? std::min(1.0f, static_cast<float>(since_seen_ / c_.memory_horizon)) : 1.0f);
    put(ever_seen_ ? 1.0f : 0.0f);
  }
  if (c_.elapsed) put(std::min(1.0f, static_cast<float>(decisions_) / static_cast<float>(decision_limit_)));
  ++decisions_;
  if (c_.image) {
    const int w = c_.image_width, h = c_.image_height, plane = w * h;
    const bool ok = f.image && !f.image->empty() && f.image->type() == CV_8UC3;
    if (!ok) {
      ++missing_images_;
      for (int i = 0; i < 3 * plane; ++i) out[k + i] = 0.0f;
    } else {
      cv::resize(*f.image, small_, cv::Size(w, h), 0, 0, cv::INTER_AREA);
      for (int r = 0; r < h; ++r) {
        const uint8_t* row = small_.ptr<uint8_t>(r);
        for (int col = 0; col < w; ++col) {
          for (int ch = 0; ch < 3; ++ch) out[k + ch * plane + r * w + col] = row[col * 3 + ch] / 255.0f;
        }
      }
    }
    k += 3 * plane;
  }
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
