#pragma once
// Shared rostest helpers: wait for a condition with a timeout while spinning, never a bare sleep.
#include <ros/ros.h>

#include <functional>

namespace yamabico_rl {
namespace test {

/** @brief Spins until `cond` holds or `timeout` [s] of wall time passed; returns whether it held. */
inline bool waitFor(const std::function<bool()>& cond, double timeout = 10.0) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (cond()) return true;
    ros::WallDuration(0.002).sleep();
  }
  ros::spinOnce();
  return cond();
}

}  // namespace test
}  // namespace yamabico_rl
