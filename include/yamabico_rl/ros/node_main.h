#pragma once
/**
 * @file node_main.h
 * @brief The one main() of every node: init, construct the *Ros wrapper (which reads and checks its
 * parameters), spin; a start-up error is printed once as FATAL and the process exits with status 1.
 */
#include <ros/ros.h>

#include <exception>

namespace yamabico_rl {

template <class Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, nh_priv("~");
  try {
    Node node(nh, nh_priv);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace yamabico_rl
