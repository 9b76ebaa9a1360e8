// yaw.h: the planar orientation the simulator, the emulator and the base driver put in their odometry
// and tf, and the emulator reads back.
#include <gtest/gtest.h>

#include <cmath>

#include "yamabico_rl/ros/yaw.h"

using yamabico_rl::yawOf;
using yamabico_rl::yawQuaternion;

TEST(Yaw, KnownQuaternions) {
  const geometry_msgs::Quaternion zero = yawQuaternion(0.0);
  EXPECT_DOUBLE_EQ(zero.x, 0.0);
  EXPECT_DOUBLE_EQ(zero.y, 0.0);
  EXPECT_DOUBLE_EQ(zero.z, 0.0);
  EXPECT_DOUBLE_EQ(zero.w, 1.0);
  const geometry_msgs::Quaternion left = yawQuaternion(M_PI / 2);  // a quarter turn to the left
  EXPECT_NEAR(left.z, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(left.w, std::sqrt(0.5), 1e-15);
}

TEST(Yaw, RoundTripIsExactToRoundingAndUnitNorm) {
  for (int i = -179; i <= 180; ++i) {
    const double yaw = i * M_PI / 180.0;
    const geometry_msgs::Quaternion q = yawQuaternion(yaw);
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-15) << i;
    EXPECT_NEAR(yawOf(q), yaw, 1e-12) << i;
  }
  // Beyond (-pi, pi] the angle comes back wrapped.
  EXPECT_NEAR(yawOf(yawQuaternion(3 * M_PI / 2)), -M_PI / 2, 1e-12);
}
