// q_policy: vision + sonar states in, wheel commands out, greedy or learning (see include/yamabico_rl/ros/policy_ros.h).
#include <ros/ros.h>

#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/policy_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "q_policy");
  ros::NodeHandle nh, nh_priv("~");
  try {
    yamabico_rl::PolicyRos node(nh, nh_priv);
    ros::spin();
    node.save();  // learn mode: the table as it is at shutdown
    return node.failed() ? 1 : 0;
  } catch (const std::exception& e) {
    ROS_FATAL("q_policy: %s", e.what());
    return yamabico_rl::kConfigErrorStatus;
  }
}
