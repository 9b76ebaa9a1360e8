// yamabico_base_emulator: a Yamabico base on a pseudo-terminal, driving the simulated robot
// (see include/yamabico_rl/ros/base_emulator_ros.h).
#include "yamabico_rl/ros/base_emulator_ros.h"
#include "yamabico_rl/ros/node_main.h"

int main(int argc, char** argv) {
  return yamabico_rl::runNode<yamabico_rl::BaseEmulatorRos>(argc, argv, "yamabico_base_emulator");
}
