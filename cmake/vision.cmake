# Vision: the yellow-blob tracker, the 11 vision states, debug drawing, synthetic and camera-like scenes,
# the colour calibration and the image input (yamabico_vision, ROS-free); the target_tracker node (and
# nodelet); the tools track (also --calibrate), bench tracker, bench vision_accuracy (the simulator's
# images against its geometry) and bench camera (camera-like images against their truth); their tests.
file(GLOB YAMABICO_VISION_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/vision/*.cpp)
yamabico_add_core_library(yamabico_vision ${YAMABICO_VISION_SRC} LIBS ${OpenCV_LIBS})

yamabico_add_ros_library(yamabico_tracker_ros src/ros/tracker_ros.cpp LIBS yamabico_vision yamabico_common yamabico_ros_common)
yamabico_add_program(target_tracker src/nodes/target_tracker_node.cpp yamabico_tracker_ros)

# highgui: the clickable ROI of `track --calibrate --select` (OpenCV defines a target per module).
yamabico_add_program(yamabico_track src/tools/track.cpp yamabico_vision yamabico_common opencv_highgui)
yamabico_add_program(yamabico_bench_tracker src/tools/bench_tracker.cpp yamabico_vision yamabico_sim_core yamabico_common)
yamabico_add_program(yamabico_bench_vision_accuracy src/tools/eval_tracker.cpp yamabico_vision yamabico_sim_core)
yamabico_add_program(yamabico_bench_camera src/tools/bench_camera.cpp yamabico_vision yamabico_sim_core)

yamabico_add_gtest(test_blob_tracker test/unit/test_blob_tracker.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_blob_tracker_pieces test/unit/test_blob_tracker_pieces.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_highlight_edge test/unit/test_highlight_edge.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_camera_like_scene test/unit/test_camera_like_scene.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_image_input test/unit/test_image_input.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_colour_calibration test/unit/test_colour_calibration.cpp yamabico_vision yamabico_common
                   ${OpenCV_LIBS})
if(CATKIN_ENABLE_TESTING)
  # It also runs `yamabico_track --calibrate` end to end.
  target_compile_definitions(test_colour_calibration PRIVATE YAMABICO_TRACK_TOOL="$<TARGET_FILE:yamabico_track>")
  add_dependencies(test_colour_calibration yamabico_track)
endif()
yamabico_add_gtest(test_blob_tracker_config test/unit/test_blob_tracker_config.cpp yamabico_vision yamabico_common)
yamabico_add_gtest(test_vision_state test/unit/test_vision_state.cpp yamabico_vision)
yamabico_add_rostest_gtest(test_tracker_node test/ros/tracker.test test/ros/test_tracker_node.cpp
                           LIBS yamabico_vision yamabico_common NEEDS target_tracker)
