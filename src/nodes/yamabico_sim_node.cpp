// yamabico_sim: the Box2D Yamabico simulator node (see include/yamabico_rl/ros/sim_ros.h).
#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/sim_ros.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::SimRos>(argc, argv, "yamabico_sim"); }
