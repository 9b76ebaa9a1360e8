#include "yamabico_rl/learning/baseline.h"

#include <algorithm>
#include <cmath>

namespace yamabico_rl {
namespace learning {
namespace {
int act(int left, int right) { return actionIndex(sim::WheelLevels{left, right}); }
}  // namespace

int BaselineController::act(const Observation& obs, std::mt19937_64&) {
  // Front sonars: first_ + 0 (-90 deg, right) ... first_ + 6 (+90 deg, left); 3 straight ahead.
  auto d = [&](int i) { return obs.ranges[static_cast<size_t>(first_ + i)]; };
  const double ahead = std::min({d(2), d(3), d(4)});
  // Sonars cannot tell the target from an obstacle: what the camera sees large and centred ahead is
  // the target, and the robot drives on into it.
  const bool target_ahead = obs.detection.visible && vision::isSeenState(obs.vision) &&
                            vision::stateSize(obs.vision) == vision::Size::Large &&
                            std::fabs(obs.detection.cx_norm - 0.5) < 0.25;
  const bool blocked = !target_ahead && (ahead < c_.avoid_distance || d(1) < c_.side_distance || d(5) < c_.side_distance);
  if (blocked) {
    clear_ = c_.clear_periods;
    avoiding_ = true;
    if (d(3) < c_.backup_distance) return learning::act(-1, -1);
    const double right_space = std::min({d(0), d(1), d(2)});
    const double left_space = std::min({d(4), d(5), d(6)});
    return left_space >= right_space ? learning::act(-1, 1) : learning::act(1, -1);  // turn in place
  }
  if (avoiding_ && clear_ > 0) {  // get past the obstacle before looking for the target again
    --clear_;
    return learning::act(1, 1);
  }
  avoiding_ = false;
  if (obs.detection.visible) {
    const double x = obs.detection.cx_norm - 0.5;
    if (x < -c_.centre_band) return learning::act(0, 1);  // target on the left: veer left
    if (x > c_.centre_band) return learning::act(1, 0);
    return learning::act(1, 1);
  }
  return obs.vision == vision::kStateLostRight ? learning::act(1, -1) : learning::act(-1, 1);
}

}  // namespace learning
}  // namespace yamabico_rl
