#include "yamabico_rl/base/odometry.h"

#include <cmath>

namespace yamabico_rl {
namespace base {

void DiffDriveOdometry::update(int32_t left_ticks, int32_t right_ticks) {
  if (!has_baseline_) {
    last_left_ = left_ticks;
    last_right_ = right_ticks;
    has_baseline_ = true;
    return;
  }
  // Differences modulo 2^32, read as signed: correct across a wrap.
  const auto diff = [](int32_t now, int32_t before) {
    return static_cast<int32_t>(static_cast<uint32_t>(now) - static_cast<uint32_t>(before));
  };
  const double dl = diff(left_ticks, last_left_) / ticks_per_metre_;
  const double dr = diff(right_ticks, last_right_) / ticks_per_metre_;
  last_left_ = left_ticks;
  last_right_ = right_ticks;
  const double ds = 0.5 * (dl + dr);
  const double dtheta = (dr - dl) / wheel_track_;
  const double mid = theta_ + 0.5 * dtheta;
  x_ += ds * std::cos(mid);
  y_ += ds * std::sin(mid);
  theta_ = std::remainder(theta_ + dtheta, 2.0 * M_PI);
  if (theta_ <= -M_PI) theta_ += 2.0 * M_PI;
}

}  // namespace base
}  // namespace yamabico_rl
