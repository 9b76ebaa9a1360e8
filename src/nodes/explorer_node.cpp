// yamabico_explorer: random wheel commands, the recording of the front sonar ranges (see include/yamabico_rl/ros/explorer_ros.h).
#include "yamabico_rl/ros/explorer_ros.h"
#include "yamabico_rl/ros/node_main.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::ExplorerRos>(argc, argv, "yamabico_explorer"); }
