#include "yamabico_rl/learning/baseline.h"

#include <algorithm>
#include <cmath>

namespace yamabico_rl {
namespace learning {
namespace {
int act(int left, int right) { return actionIndex(sim::WheelLevels{left, right}); }
}  // namespace

void BaselineController::reset() {
  clear_ = 0;
  turn_dir_ = 0;
  search_ = 0;
  wander_ = 0;
}

double BaselineController::targetSonarRange(const vision::Detection& d) const {
  if (!d.visible || d.image_width <= 0) return -1.0;
  if (d.bbox.x <= 0 || d.bbox.x + d.bbox.width >= d.image_width) return -1.0;  // cut by the border
  const double half_angle = 0.5 * d.bbox_norm.width * sim::deg2rad(c_.camera_hfov_deg);
  if (half_angle <= 1e-6) return -1.0;
  const double camera_to_centre = 0.5 * c_.target_diameter / std::sin(half_angle);
  return camera_to_centre + c_.camera_ahead - c_.sonar_ring_radius - 0.5 * c_.target_diameter;
}

int BaselineController::act(const Observation& obs, std::mt19937_64&) {
  // Front sonars: first_ + 0 (-90 deg, right) ... first_ + 6 (+90 deg, left); 3 straight ahead.
  auto d = [&](int i) { return obs.ranges[static_cast<size_t>(first_ + i)]; };
  const double ahead = std::min({d(2), d(3), d(4)});
  const vision::Detection& det = obs.detection;
  const bool visible = det.visible && vision::isSeenState(obs.vision);
  if (visible) {
    search_ = 0;
    wander_ = 0;
  }
  // Sonars cannot tell the target from an obstacle: what the camera sees centred at the range the
  // front sonars read is the target, and the robot drives on into it. A target too close to be
  // measured (cut by the image border) and seen large counts as ahead when it fills the centre.
  bool target_ahead = false;
  if (visible && std::fabs(det.cx_norm - 0.5) < 0.25) {
    const double expected = targetSonarRange(det);
    if (expected >= 0.0) {
      target_ahead = ahead > expected - c_.target_margin;
    } else {
      target_ahead = vision::stateSize(obs.vision) == vision::Size::Large && det.bbox_norm.width > 0.5;
    }
  }
  const bool blocked = !target_ahead && (ahead < c_.avoid_distance || d(1) < c_.side_distance || d(5) < c_.side_distance);
  if (blocked) {
    clear_ = c_.clear_periods;
    if (d(3) < c_.backup_distance) return learning::act(-1, -1);
    if (turn_dir_ == 0) {
      const double right_space = std::min({d(0), d(1), d(2)});
      const double left_space = std::min({d(4), d(5), d(6)});
      turn_dir_ = left_space >= right_space ? 1 : -1;
    }
    return turn_dir_ > 0 ? learning::act(-1, 1) : learning::act(1, -1);  // turn in place
  }
  turn_dir_ = 0;
  if (clear_ > 0) {  // get past the obstacle before looking for the target again
    --clear_;
    return learning::act(1, 1);
  }
  if (visible) {
    const double x = det.cx_norm - 0.5;
    if (x < -c_.turn_band) return learning::act(-1, 1);
    if (x > c_.turn_band) return learning::act(1, -1);
    if (x < -c_.centre_band) return learning::act(0, 1);  // target on the left: veer left
    if (x > c_.centre_band) return learning::act(1, 0);
    return learning::act(1, 1);
  }
  // Search: turn towards the side it was lost on; when a whole turn did not find it, move on.
  if (wander_ > 0) {
    --wander_;
    if (wander_ == 0) search_ = 0;
    return learning::act(1, 1);
  }
  if (++search_ > c_.search_periods) {
    wander_ = c_.wander_periods;
    search_ = 0;
    return learning::act(1, 1);
  }
  return obs.vision == vision::kStateLostRight ? learning::act(1, -1) : learning::act(-1, 1);
}

}  // namespace learning
}  // namespace yamabico_rl
