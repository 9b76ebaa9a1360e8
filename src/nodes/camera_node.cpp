// yamabico_camera (the node `camera`): frames from a V4L device, a video file, a folder of images or an image, published as
// camera/image_raw and camera/camera_info (see include/yamabico_rl/ros/camera_ros.h).
#include "yamabico_rl/ros/camera_ros.h"
#include "yamabico_rl/ros/node_main.h"

int main(int argc, char** argv) { return yamabico_rl::runNode<yamabico_rl::CameraRos>(argc, argv, "camera"); }
