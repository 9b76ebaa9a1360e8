// yamabico_base: the RS232C driver of the Yamabico's base (see include/yamabico_rl/ros/base_ros.h).
#include "yamabico_rl/ros/base_ros.h"
#include "yamabico_rl/ros/node_main.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::BaseRos>(argc, argv, "yamabico_base"); }
