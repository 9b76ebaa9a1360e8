// target_tracker: finds the yellow target in the camera image and publishes its observation and
// vision state (see include/yamabico_rl/ros/tracker_ros.h).
#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/tracker_ros.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::TrackerRos>(argc, argv, "target_tracker"); }
