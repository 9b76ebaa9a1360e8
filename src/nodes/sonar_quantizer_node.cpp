// sonar_quantizer: sonar arrays in, sonar states out (see include/yamabico_rl/ros/quantizer_ros.h).
#include <ros/ros.h>

#include "yamabico_rl/ros/quantizer_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sonar_quantizer");
  ros::NodeHandle nh, nh_priv("~");
  try {
    yamabico_rl::QuantizerRos node(nh, nh_priv);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("sonar_quantizer: %s", e.what());
    return 1;
  }
  return 0;
}
