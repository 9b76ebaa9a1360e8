#pragma once
/**
 * @file perception.h
 * @brief One observation of the robot, exactly as the node graph makes it: the camera image is
 * rendered and tracked (vision::BlobTracker, vision::VisionState), the 7 front sonars are quantized
 * (sonar::SonarQuantizer), and the two states are combined (learning::StateSpace). The trainer, the
 * evaluator and the tools use it; the nodes run the same objects one per node.
 */
#include <opencv2/core.hpp>

#include <array>
#include <vector>

#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace learning {

struct Observation {
  int vision = 0;               //!< vision state 0..10
  int sonar = 0;                //!< sonar state 0..N+127
  int state = 0;                //!< combined index
  vision::Detection detection;  //!< the tracker's result
  sonar::SonarState sonar_state;
  std::vector<double> ranges;   //!< [m] all 12 sonar ranges (the in-process loop; the node has only the front ones)
  /** @brief [m] the 7 front ranges as read, sonar 0 (-90 deg) first (NaN: a reading that was not valid). */
  std::array<double, sonar::kFrontSonars> front_ranges{};
};

class Perception {
 public:
  Perception(const vision::TrackerConfig& tracker, const sonar::SonarQuantizer& quantizer);

  const StateSpace& space() const { return space_; }
  const sonar::SonarQuantizer& quantizer() const { return quantizer_; }

  /** @brief Renders, tracks, reads and quantizes the sonars of `world` now. */
  const Observation& observe(sim::World& world);
  /** @brief The same from an image and the sonar ranges (the ROS path's inputs). */
  const Observation& observe(const cv::Mat& bgr, const std::vector<double>& ranges);
  /** @brief Start of an episode: forget on which side the target was last seen. */
  void reset() { vision_state_.reset(); }
  const Observation& last() const { return obs_; }

 private:
  vision::BlobTracker tracker_;
  vision::VisionState vision_state_;
  sonar::SonarQuantizer quantizer_;
  StateSpace space_;
  cv::Mat image_;
  Observation obs_;
};

/**
 * @brief An observation typical of the combined state @p state, for asking a policy about a state rather
 * than about a reading (`./yamabico policy values`, analyze): the tracker's measures at the middle of the
 * vision state's position and size bins of @p tracker (a square blob; not visible in the lost states, the
 * last centroid on the lost side), and the 7 front ranges of the far-zone node's prototype or, in the near
 * zone, half D_T for each occupied sonar of the code and the map's maximum range for the others (all 12
 * ranges, the back ones at maximum range). Throws std::out_of_range for a state outside the space.
 */
Observation representativeObservation(const StateSpace& space, const sonar::SonarQuantizer& quantizer,
                                      const vision::TrackerConfig& tracker, int state);

}  // namespace learning
}  // namespace yamabico_rl
