#pragma once
/**
 * @file odometry.h
 * @brief Dead reckoning of a differential-drive base from cumulative wheel encoder counts
 * (wrapping int32), as the ODOMETRY frames of protocol.h carry them. ROS-free.
 */
#include <cstdint>

namespace yamabico_rl {
namespace base {

class DiffDriveOdometry {
 public:
  /** @param ticks_per_metre encoder counts per metre of wheel travel; @param wheel_track [m]. */
  DiffDriveOdometry(double ticks_per_metre = 10000.0, double wheel_track = 0.34)
      : ticks_per_metre_(ticks_per_metre), wheel_track_(wheel_track) {}

  void setGeometry(double ticks_per_metre, double wheel_track) {
    ticks_per_metre_ = ticks_per_metre;
    wheel_track_ = wheel_track;
  }
  /** @brief Forgets the encoder baseline (a new session: the base may have restarted); keeps the pose. */
  void rebase() { has_baseline_ = false; }
  /** @brief Pose back to the origin, baseline forgotten. */
  void reset() {
    x_ = y_ = theta_ = 0.0;
    has_baseline_ = false;
  }

  /**
   * @brief Integrates the travel since the last counts (midpoint rule). The first counts after
   * rebase() only set the baseline. Counter wrap-around is handled (differences modulo 2^32).
   */
  void update(int32_t left_ticks, int32_t right_ticks);

  double x() const { return x_; }          //!< [m] in the odometry frame
  double y() const { return y_; }          //!< [m]
  double theta() const { return theta_; }  //!< [rad] wrapped to (-pi, pi]
  /** @brief Body velocity from wheel speeds [m/s]: forward [m/s] and yaw rate [rad/s]. */
  void bodyVelocity(double left, double right, double& forward, double& yaw_rate) const {
    forward = 0.5 * (left + right);
    yaw_rate = (right - left) / wheel_track_;
  }

 private:
  double ticks_per_metre_;
  double wheel_track_;
  bool has_baseline_ = false;
  int32_t last_left_ = 0, last_right_ = 0;
  double x_ = 0.0, y_ = 0.0, theta_ = 0.0;
};

}  // namespace base
}  // namespace yamabico_rl
