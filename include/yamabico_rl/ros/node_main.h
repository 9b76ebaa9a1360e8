#pragma once
/**
 * @file node_main.h
 * @brief The one main() of every node: init, construct the *Ros wrapper (which reads and checks its
 * parameters), spin; a start-up error (a refused file or parameter) is printed once as FATAL and the
 * process exits with kConfigErrorStatus, so that scripts/yamabico_launch ends the launch instead of
 * respawning a node that would refuse the same input again.
 * A node that can fail while running (it shuts ROS down itself) has `int exitStatus() const`,
 * which becomes the process's status.
 */
#include <ros/ros.h>

#include <exception>
#include <type_traits>
#include <utility>

namespace yamabico_rl {

/**
 * @brief Exit status of a node that refused its configuration at start-up (sysexits.h EX_CONFIG).
 * Any other non-zero status is a failure while running, which respawn may cure.
 */
constexpr int kConfigErrorStatus = 78;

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
    return kConfigErrorStatus;
  }
  return 0;
}

}  // namespace yamabico_rl
