#include "yamabico_rl/learning/perception.h"

#include <algorithm>

namespace yamabico_rl {
namespace learning {

Perception::Perception(const vision::TrackerConfig& tracker, const sonar::SonarQuantizer& quantizer)
    : tracker_(tracker), vision_state_(tracker.state), quantizer_(quantizer),
      space_(vision::kNumVisionStates, quantizer.stateCount()) {}

const Observation& Perception::observe(sim::World& world) {
  world.render(image_);
  world.sonarRanges(obs_.ranges);
  return observe(image_, obs_.ranges);
}

const Observation& Perception::observe(const cv::Mat& bgr, const std::vector<double>& ranges) {
  obs_.detection = tracker_.detect(bgr, vision::Encoding::Bgr8);
  obs_.vision = vision_state_.update(obs_.detection.visible, obs_.detection.cx_norm, obs_.detection.size_measure);
  if (&ranges != &obs_.ranges) obs_.ranges = ranges;
  const int first = quantizer_.config().first_sonar;
  if (static_cast<int>(ranges.size()) < first + sonar::kFrontSonars) {
    throw std::invalid_argument("perception needs at least " + std::to_string(first + sonar::kFrontSonars) + " sonar ranges");
  }
  for (int i = 0; i < sonar::kFrontSonars; ++i) obs_.front_ranges[static_cast<size_t>(i)] = ranges[static_cast<size_t>(first + i)];
  obs_.sonar_state = quantizer_.quantize(ranges.data() + first);
  obs_.sonar = obs_.sonar_state.state;
  obs_.state = space_.index(obs_.vision, obs_.sonar);
  return obs_;
}

Observation representativeObservation(const StateSpace& space, const sonar::SonarQuantizer& quantizer,
                                      const vision::TrackerConfig& tracker, int state) {
  Observation o;
  space.split(state, o.vision, o.sonar);
  o.state = state;
  const vision::VisionStateConfig& vs = tracker.state;
  vision::Detection& d = o.detection;
  d.image_width = 160;
  d.image_height = 120;
  if (vision::isSeenState(o.vision)) {
    const double left = vs.position_left_max, right = vs.position_right_min;
    const double x[vision::kNumPositions] = {left / 2, (left + right) / 2, (right + 1.0) / 2};
    const double m = vs.size_medium_min, l = vs.size_large_min;
    const double h[vision::kNumSizes] = {m / 2, (m + l) / 2, (l + 1.0) / 2};
    d.visible = true;
    d.cx_norm = x[static_cast<int>(vision::statePosition(o.vision))];
    d.size_measure = h[static_cast<int>(vision::stateSize(o.vision))];
    d.cy_norm = 0.5;
    d.bbox_norm = cv::Rect2d(d.cx_norm - d.size_measure * 0.375, 0.5 - d.size_measure / 2, d.size_measure * 0.75, d.size_measure);
    d.area_norm = d.bbox_norm.width * d.bbox_norm.height;
    d.cx = d.cx_norm * d.image_width - 0.5;
    d.cy = d.cy_norm * d.image_height - 0.5;
    d.bbox = cv::Rect(static_cast<int>(d.bbox_norm.x * d.image_width), static_cast<int>(d.bbox_norm.y * d.image_height),
                      static_cast<int>(d.bbox_norm.width * d.image_width), static_cast<int>(d.bbox_norm.height * d.image_height));
    d.area = d.bbox.area();
    d.size_height = d.bbox.height;
  } else {
    d.cx_norm = o.vision == vision::kStateLostLeft ? 0.0 : 1.0;  // where it was seen last
  }
  const sonar::KohonenMap& map = quantizer.map();
  const int first = quantizer.config().first_sonar;
  o.ranges.assign(static_cast<size_t>(std::max(12, first + sonar::kFrontSonars)), map.maxRange());
  if (o.sonar < quantizer.firstNearState()) {
    const Eigen::VectorXd w = map.weight(o.sonar);
    for (int i = 0; i < sonar::kFrontSonars; ++i) o.ranges[static_cast<size_t>(first + i)] = w(i) * map.maxRange();
  } else {
    const int code = o.sonar - quantizer.firstNearState();
    for (int i = 0; i < sonar::kFrontSonars; ++i) {
      if ((code >> i) & 1) o.ranges[static_cast<size_t>(first + i)] = quantizer.config().near_threshold / 2;
    }
  }
  for (int i = 0; i < sonar::kFrontSonars; ++i) o.front_ranges[static_cast<size_t>(i)] = o.ranges[static_cast<size_t>(first + i)];
  o.sonar_state = quantizer.quantize(o.ranges.data() + first);
  return o;
}

}  // namespace learning
}  // namespace yamabico_rl
