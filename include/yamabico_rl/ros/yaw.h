#pragma once
/**
 * @file yaw.h
 * @brief Planar orientation to and from geometry_msgs/Quaternion (a rotation about z only), header-only
 * so that the base driver, which links no simulator code, shares it with the simulator and the emulator.
 */
#include <geometry_msgs/Quaternion.h>

#include <cmath>

namespace yamabico_rl {

/** @brief The quaternion of a rotation by `yaw` [rad] about z. */
inline geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

/** @brief [rad] The rotation about z of a quaternion, in (-pi, pi]. */
inline double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace yamabico_rl
