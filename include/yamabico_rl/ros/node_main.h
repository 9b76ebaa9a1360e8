#pragma once
/**
 * @file node_main.h
 * @brief The one main() of every node: init, construct the *Ros wrapper (which reads and checks its
 * parameters), spin; a start-up error is printed once as FATAL and the process exits with status 1.
 * A node that can fail while running (it shuts ROS down itself) has `int exitStatus() const`,
 * which becomes the process's status.
 */
#include <ros/ros.h>

#include <exception>
#include <type_traits>
#include <utility>

namespace yamabico_rl {

namespace detail {
template <class Node, class = void>
struct HasExitStatus : std::false_type {};
template <class Node>
struct HasExitStatus<Node, std::void_t<decltype(std::declval<Node&>().exitStatus())>> : std::true_type {};
}  // namespace detail

template <class Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, nh_priv("~");
  try {
    Node node(nh, nh_priv);
    ros::spin();
    if constexpr (detail::HasExitStatus<Node>::value) return node.exitStatus();
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace yamabico_rl
