// target_tracker: finds the yellow target in the camera image and publishes its observation and
// vision state (see include/yamabico_rl/ros/tracker_ros.h).
#include <ros/ros.h>

#include "yamabico_rl/ros/tracker_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "target_tracker");
  ros::NodeHandle nh, nh_priv("~");
  try {
    yamabico_rl::TrackerRos tracker(nh, nh_priv);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("target_tracker: %s", e.what());
    return 1;
  }
  return 0;
}
