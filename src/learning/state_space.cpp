#include "yamabico_rl/learning/state_space.h"

namespace yamabico_rl {
namespace learning {

namespace {
const char* const kActionNames[kNumActions] = {"Bw/Bw", "Bw/St", "Bw/Fw", "St/Bw", "St/St",
                                               "St/Fw", "Fw/Bw", "Fw/St", "Fw/Fw"};
}

sim::WheelLevels actionLevels(int action) {
  if (action < 0 || action >= kNumActions) throw std::out_of_range("action index " + std::to_string(action) + " is not in 0..8");
  return sim::WheelLevels{action / 3 - 1, action % 3 - 1};
}

int actionIndex(const sim::WheelLevels& levels) {
  if (!levels.valid()) throw std::invalid_argument("wheel levels must be -1, 0 or +1");
  return (levels.left + 1) * 3 + (levels.right + 1);
}

const char* actionName(int action) { return action >= 0 && action < kNumActions ? kActionNames[action] : "?"; }

StateSpace::StateSpace(int vision_states, int sonar_states) : vision_(vision_states), sonar_(sonar_states) {
  if (vision_states < 1 || sonar_states < 1) throw std::invalid_argument("state space dimensions must be positive");
}

int StateSpace::index(int v, int s) const {
  if (v < 0 || v >= vision_ || s < 0 || s >= sonar_) {
    throw std::out_of_range("state (" + std::to_string(v) + ", " + std::to_string(s) + ") is outside " +
                            std::to_string(vision_) + " x " + std::to_string(sonar_));
  }
  return v * sonar_ + s;
}

void StateSpace::split(int state, int& v, int& s) const {
  if (state < 0 || state >= size()) throw std::out_of_range("state " + std::to_string(state) + " is outside 0.." + std::to_string(size() - 1));
  v = state / sonar_;
  s = state % sonar_;
}

}  // namespace learning
}  // namespace yamabico_rl
