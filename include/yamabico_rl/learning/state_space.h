#pragma once
/**
 * @file state_space.h
 * @brief The combined state space and the action set of the paper (sections 3 and 4.2), named in
 * one place that the trainer, the policy node, the tools and the docs share.
 *
 * State: vision state v (0..10, see vision/vision_state.h) x sonar state s (0..N+127 with an N-node
 * Kohonen map, see sonar/sonar_state.h): index = v * sonarStates() + s; 11 x 224 = 2464 by default.
 *
 * Actions: the 9 combinations of the wheel levels {-1 backward, 0 stop, +1 forward}:
 * index = (left + 1) * 3 + (right + 1).
 * @code
 *   0 Bw/Bw  1 Bw/St  2 Bw/Fw  3 St/Bw  4 St/St  5 St/Fw  6 Fw/Bw  7 Fw/St  8 Fw/Fw     (left/right)
 * @endcode
 */
#include <stdexcept>
#include <string>

#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace learning {

constexpr int kNumActions = 9;

/** @brief Wheel levels of an action index (0..8); throws std::out_of_range outside. */
sim::WheelLevels actionLevels(int action);
/** @brief Action index of wheel levels; throws std::invalid_argument for levels outside {-1, 0, 1}. */
int actionIndex(const sim::WheelLevels& levels);
/** @brief "Fw/Fw" style name (left/right, the paper's Fw, St, Bw); "?" outside 0..8. */
const char* actionName(int action);

/** @brief The vision x sonar product space. */
class StateSpace {
 public:
  /** @param vision_states 11 in the paper; @param sonar_states 224 with the paper's 96-node map. */
  StateSpace(int vision_states, int sonar_states);

  int visionStates() const { return vision_; }
  int sonarStates() const { return sonar_; }
  int size() const { return vision_ * sonar_; }

  /** @brief Combined index; throws std::out_of_range when either part is out of range. */
  int index(int vision_state, int sonar_state) const;
  /** @brief The parts of a combined index; throws std::out_of_range. */
  void split(int state, int& vision_state, int& sonar_state) const;
  bool operator==(const StateSpace& o) const { return vision_ == o.vision_ && sonar_ == o.sonar_; }
  bool operator!=(const StateSpace& o) const { return !(*this == o); }

 private:
  int vision_;
  int sonar_;
};

}  // namespace learning
}  // namespace yamabico_rl
