# Vision: the yellow-blob tracker, the 11 vision states, debug drawing and synthetic scenes (yamabico_vision,
# ROS-free); the target_tracker node (and nodelet); the tools track, bench tracker and bench vision_accuracy
# (the simulator's images against its geometry); their tests.
file(GLOB YAMABICO_VISION_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/vision/*.cpp)
yamabico_add_core_library(yamabico_vision ${YAMABICO_VISION_SRC} LIBS ${OpenCV_LIBS})

yamabico_add_ros_library(yamabico_tracker_ros src/ros/tracker_ros.cpp LIBS yamabico_vision)
yamabico_add_program(target_tracker src/nodes/target_tracker_node.cpp yamabico_tracker_ros)

yamabico_add_program(yamabico_track src/tools/track.cpp yamabico_vision yamabico_common)
yamabico_add_program(yamabico_bench_tracker src/tools/bench_tracker.cpp yamabico_vision yamabico_sim_core yamabico_common)
yamabico_add_program(yamabico_bench_vision_accuracy src/tools/eval_tracker.cpp yamabico_vision yamabico_sim_core)

yamabico_add_gtest(test_blob_tracker test/unit/test_blob_tracker.cpp yamabico_vision ${OpenCV_LIBS})
yamabico_add_gtest(test_blob_tracker_config test/unit/test_blob_tracker_config.cpp yamabico_vision yamabico_common)
yamabico_add_gtest(test_vision_state test/unit/test_vision_state.cpp yamabico_vision)
yamabico_add_rostest_gtest(test_tracker_node test/ros/tracker.test test/ros/test_tracker_node.cpp
                           LIBS yamabico_vision NEEDS target_tracker)
