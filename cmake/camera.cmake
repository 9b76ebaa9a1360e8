# Camera: frames from a V4L device, a video file or a folder of images (yamabico_camera_source, ROS-free),
# and the `camera` node (executable yamabico_camera) that publishes them on the robot (launch/camera.launch,
# included by robot.launch); their tests.
yamabico_add_core_library(yamabico_camera_source src/camera/frame_source.cpp
                          LIBS opencv_videoio opencv_imgcodecs opencv_core)  # only this area needs videoio

find_package(camera_info_manager REQUIRED)
yamabico_add_ros_library(yamabico_camera_ros src/ros/camera_ros.cpp
                         LIBS yamabico_camera_source yamabico_ros_common ${camera_info_manager_LIBRARIES})
target_include_directories(yamabico_camera_ros SYSTEM PUBLIC ${camera_info_manager_INCLUDE_DIRS})
yamabico_add_program(yamabico_camera src/nodes/camera_node.cpp yamabico_camera_ros)

yamabico_add_gtest(test_frame_source test/unit/test_frame_source.cpp yamabico_camera_source)
# The camera on a folder of images into the tracker and q_policy: frames, camera_info, and the robot
# stopped with the reasons on /diagnostics when the frames stop.
yamabico_add_rostest_gtest(test_camera_node test/ros/camera.test test/ros/test_camera_node.cpp
                           NEEDS yamabico_camera target_tracker q_policy)
# The same through robot.launch (its camera on that folder, its base on the emulator's pty).
yamabico_add_rostest(test/ros/robot_camera.test NEEDS test_camera_node yamabico_camera yamabico_base_node
                     yamabico_base_emulator yamabico_urdf target_tracker sonar_quantizer q_policy)
