// sonar_quantizer: sonar arrays in, sonar states out (see include/yamabico_rl/ros/quantizer_ros.h).
#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/quantizer_ros.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::QuantizerRos>(argc, argv, "sonar_quantizer"); }
