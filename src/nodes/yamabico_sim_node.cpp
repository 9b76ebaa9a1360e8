// yamabico_sim: the Box2D Yamabico simulator node (see include/yamabico_rl/ros/sim_ros.h).
#include <ros/ros.h>

#include "yamabico_rl/ros/sim_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "yamabico_sim");
  ros::NodeHandle nh, nh_priv("~");
  try {
    yamabico_rl::SimRos sim(nh, nh_priv);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("yamabico_sim: %s", e.what());
    return 1;
  }
  return 0;
}
