# Camera: frames from a V4L device, a video file or a folder of images (ROS-free core), and the
# `camera` node (executable yamabico_camera) that publishes them on the robot (launch/camera.launch,
# included by robot.launch).

add_library(yamabico_camera_source src/camera/frame_source.cpp)
# OpenCV defines a target per module; the rest of the package needs no videoio.
target_link_libraries(yamabico_camera_source PUBLIC opencv_videoio opencv_imgcodecs opencv_core)

find_package(camera_info_manager REQUIRED)
add_library(yamabico_camera_ros src/ros/camera_ros.cpp)
target_include_directories(yamabico_camera_ros SYSTEM PUBLIC ${camera_info_manager_INCLUDE_DIRS})
target_link_libraries(yamabico_camera_ros yamabico_camera_source yamabico_ros_common ${camera_info_manager_LIBRARIES}
                      ${catkin_LIBRARIES})
add_dependencies(yamabico_camera_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(yamabico_camera src/nodes/camera_node.cpp)
target_link_libraries(yamabico_camera yamabico_camera_ros)

install(TARGETS yamabico_camera_source yamabico_camera_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
yamabico_install_programs(yamabico_camera)

yamabico_add_gtest(test_frame_source test/unit/test_frame_source.cpp yamabico_camera_source)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The camera on a folder of images, into the tracker and q_policy: frames, camera_info, and the
  # robot stopped with the reasons on /diagnostics when the frames stop.
  add_rostest_gtest(test_camera_node test/ros/camera.test test/ros/test_camera_node.cpp)
  target_link_libraries(test_camera_node ${catkin_LIBRARIES})
  add_dependencies(test_camera_node ${${PROJECT_NAME}_EXPORTED_TARGETS} yamabico_camera target_tracker q_policy)
endif()
