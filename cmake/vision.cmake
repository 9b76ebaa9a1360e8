# Vision (issue 3): the yellow-blob tracker core (ROS-free), its node / nodelet, tools and tests.

# Core library: colour threshold, blob tracker, vision states, debug drawing, synthetic scenes.
file(GLOB YAMABICO_VISION_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/vision/*.cpp)
add_library(yamabico_vision ${YAMABICO_VISION_SRC})
target_link_libraries(yamabico_vision PUBLIC ${OpenCV_LIBS})

# ROS wrapper (also the target_tracker nodelet's library) and the node.
add_library(yamabico_tracker_ros src/ros/tracker_ros.cpp)
target_link_libraries(yamabico_tracker_ros yamabico_vision yamabico_common ${catkin_LIBRARIES})
add_dependencies(yamabico_tracker_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(target_tracker src/nodes/target_tracker_node.cpp)
target_link_libraries(target_tracker yamabico_tracker_ros)

# Tools behind ./yamabico: track (images -> JSON), bench tracker (speed), bench vision_accuracy
# (simulator images against the simulator's geometry), bench camera (camera-like images against their
# ground truth).
add_executable(yamabico_track src/tools/track.cpp)
# highgui: the clickable ROI of `track --calibrate --select` (OpenCV defines a target per module).
target_link_libraries(yamabico_track yamabico_vision yamabico_common opencv_highgui)
add_executable(yamabico_bench_tracker src/tools/bench_tracker.cpp)
target_link_libraries(yamabico_bench_tracker yamabico_vision yamabico_sim_core yamabico_common)
add_executable(yamabico_bench_vision_accuracy src/tools/eval_tracker.cpp)
target_link_libraries(yamabico_bench_vision_accuracy yamabico_vision yamabico_sim_core)
add_executable(yamabico_bench_camera src/tools/bench_camera.cpp)
target_link_libraries(yamabico_bench_camera yamabico_vision yamabico_sim_core)
foreach(t yamabico_track yamabico_bench_tracker yamabico_bench_vision_accuracy yamabico_bench_camera)
  target_compile_definitions(${t} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

install(TARGETS yamabico_vision yamabico_tracker_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
yamabico_install_programs(target_tracker yamabico_track yamabico_bench_tracker yamabico_bench_vision_accuracy
                          yamabico_bench_camera)

# Unit tests (no ROS master).
yamabico_add_gtest(test_blob_tracker test/unit/test_blob_tracker.cpp yamabico_vision)
yamabico_add_gtest(test_blob_tracker_pieces test/unit/test_blob_tracker_pieces.cpp yamabico_vision)
yamabico_add_gtest(test_camera_like_scene test/unit/test_camera_like_scene.cpp yamabico_vision)
yamabico_add_gtest(test_image_input test/unit/test_image_input.cpp yamabico_vision)
yamabico_add_gtest(test_colour_calibration test/unit/test_colour_calibration.cpp yamabico_vision yamabico_common)
if(TARGET test_colour_calibration)
  # It also runs `yamabico_track --calibrate` end to end.
  target_compile_definitions(test_colour_calibration PRIVATE YAMABICO_TRACK_TOOL="$<TARGET_FILE:yamabico_track>")
  add_dependencies(test_colour_calibration yamabico_track)
endif()
yamabico_add_gtest(test_blob_tracker_config test/unit/test_blob_tracker_config.cpp yamabico_vision yamabico_common)
yamabico_add_gtest(test_vision_state test/unit/test_vision_state.cpp yamabico_vision)
if(TARGET test_blob_tracker_config)
  target_compile_definitions(test_blob_tracker_config PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
foreach(t test_blob_tracker test_blob_tracker_pieces test_camera_like_scene test_colour_calibration test_image_input)
  if(TARGET ${t})
    target_link_libraries(${t} ${OpenCV_LIBS})
  endif()
endforeach()

# Node tests (rostest).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_tracker_node test/ros/tracker.test test/ros/test_tracker_node.cpp)
  target_link_libraries(test_tracker_node yamabico_vision yamabico_common ${catkin_LIBRARIES})
  add_dependencies(test_tracker_node ${${PROJECT_NAME}_EXPORTED_TARGETS} target_tracker)
endif()
