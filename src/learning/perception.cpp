#include "yamabico_rl/learning/perception.h"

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
  obs_.sonar_state = quantizer_.quantize(ranges.data() + first);
  obs_.sonar = obs_.sonar_state.state;
  obs_.state = space_.index(obs_.vision, obs_.sonar);
  return obs_;
}

}  // namespace learning
}  // namespace yamabico_rl
