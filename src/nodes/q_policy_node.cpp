// q_policy: vision + sonar states in, wheel commands out, greedy or learning (see include/yamabico_rl/ros/policy_ros.h).
#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/policy_ros.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::PolicyRos>(argc, argv, "q_policy"); }
