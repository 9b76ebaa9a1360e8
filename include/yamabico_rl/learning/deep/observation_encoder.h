#pragma once
/**
 * @file observation_encoder.h
 * @brief The deep learner's input: what the robot's own sensors give at one decision, as a vector
 * of named, normalised numbers (ObservationLayout), with a short history of earlier frames.
 *
 * A frame (one decision's reading) holds, as configured (ObservationConfig):
 *  - sonar:   the 7 front ranges as read, range / max_range (a dropout or no echo reads 1);
 *  - target:  the tracker's measures: visible (0/1), centre x and y (2 x_norm - 1), bounding box width
 *             and height (share of the image), area (share), size measure, lost_left, lost_right
 *             (the side the target was lost on, 0/1; both 0 while it is seen); all measures 0 unseen;
 *  - actions: the action that led to the frame, one-hot over the 9 (all 0 for the first frame).
 * The current frame and the frames `history` decisions back (e.g. 1,2,3) are stacked, newest first;
 * before the episode's first frame the first frame stands in (its action part all 0). Then, once, for
 * the current decision only:
 *  - memory:  where the target was seen last (centre x, size measure), how long ago (decisions /
 *             memory_horizon, at most 1) and whether it was seen yet in this episode;
 *  - elapsed: decisions so far / the episode's decision limit;
 *  - image:   the camera image shrunk (area average) to image_width x image_height, B, G, R / 255.
 *
 * Every input has a name ("sonar_3@t-2", "target_cx@t", "action_Fw/Fw@t-1", "image_b_r2_c5") and
 * an offset and scale: the encoder's raw value v enters the network as (v - offset) / scale. The
 * layout (names, offsets, scales) is saved with a model, and a model is refused by an encoder whose
 * layout differs (layoutDifference() names the first input that differs).
 *
 * Bad input: a non-finite range (NaN, +inf) counts as no echo (max range), -inf or a negative one as
 * the minimum; ranges beyond max_range are clipped. Each is counted (badRanges()), so a node can warn.
 * A missing image (image configured, none given) enters as zeros and is counted (missingImages()).
 */
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/vision/blob_tracker.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

constexpr int kFrontSonars = 7;

/** @brief Names and normalisation of every network input, in order. */
struct ObservationLayout {
  std::vector<std::string> names;
  std::vector<float> offset;
  std::vector<float> scale;

  int size() const { return static_cast<int>(names.size()); }
  void add(const std::string& name, float off, float sc) {
    names.push_back(name);
    offset.push_back(off);
    scale.push_back(sc);
  }
  bool operator==(const ObservationLayout& o) const {
    return names == o.names && offset == o.offset && scale == o.scale;
  }
  bool operator!=(const ObservationLayout& o) const { return !(*this == o); }
};

/** @brief "" when equal, else what differs first ("input 12: the model has 'sonar_5@t-1' ..."). */
std::string layoutDifference(const ObservationLayout& model, const ObservationLayout& perception);

/** @brief What the sensors give at one decision (the ROS path fills it from messages). */
struct SensorFrame {
  vision::Detection detection;  //!< the tracker's result
  int vision_state = 9;         //!< vision::VisionState's state (its lost side when not visible)
  const double* front_ranges = nullptr;  //!< [m] the 7 front sonars, sonar order (right to left)
  const cv::Mat* image = nullptr;        //!< BGR8 camera image, or nullptr (only used with image)
};

class ObservationEncoder {
 public:
  /**
   * @param c what to observe (checked)
   * @param max_range [m] the sonar's range without an echo
   * @param decision_limit decisions in an episode before its timeout (elapsed's denominator)
   */
  ObservationEncoder(const ObservationConfig& c, double max_range, int decision_limit);

  const ObservationLayout& layout() const { return layout_; }
  const ObservationConfig& config() const { return c_; }
  int size() const { return layout_.size(); }

  /** @brief Start of an episode: forgets the history and the memory. */
  void reset();
  /**
   * @brief Takes the newest frame, reached by `last_action` (-1 at the episode's start), and writes
   * the normalised observation (size() floats) to `out`.
   */
  void observe(const SensorFrame& frame, int last_action, float* out);

  long long badRanges() const { return bad_ranges_; }
  long long missingImages() const { return missing_images_; }

 private:
  struct Frame {
    float v[kFrontSonars + 9 + 9];
  };
  void makeLayout();
  void fillFrame(const SensorFrame& f, int last_action, Frame& out);

  ObservationConfig c_;
  double max_range_;
  int decision_limit_;
  std::vector<int> lags_;
  int frame_size_ = 0;
  ObservationLayout layout_;
  std::vector<Frame> ring_;  //!< the last max_lag + 1 frames, ring_[pos_] the newest
  int pos_ = 0;
  int filled_ = 0;
  int decisions_ = 0;
  bool ever_seen_ = false;
  float last_cx_ = 0.5f, last_size_ = 0.0f;
  int since_seen_ = 0;
  cv::Mat small_;
  long long bad_ranges_ = 0;
  long long missing_images_ = 0;
};

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
