# Sonar quantizer (issue 4): the Kohonen map and zone split (ROS-free core), map files, exploration
# data, the sonar_quantizer node, the yamabico_som / yamabico_bench_som tools and their tests.

# --- core -----------------------------------------------------------------------------------------
file(GLOB YAMABICO_SONAR_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sonar/*.cpp)
add_library(yamabico_sonar ${YAMABICO_SONAR_SRC})
target_link_libraries(yamabico_sonar PUBLIC yamabico_common yaml-cpp)

# --- ROS wrapper, node (and nodelet class yamabico_rl::SonarQuantizerNodelet in the same library) ---
add_library(yamabico_sonar_ros src/ros/quantizer_ros.cpp)
target_link_libraries(yamabico_sonar_ros PUBLIC yamabico_sonar yamabico_learning ${catkin_LIBRARIES})
add_dependencies(yamabico_sonar_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(sonar_quantizer src/nodes/sonar_quantizer_node.cpp)
target_link_libraries(sonar_quantizer yamabico_sonar_ros)

# --- tools ----------------------------------------------------------------------------------------
find_package(rosbag_storage REQUIRED)
add_executable(yamabico_som src/tools/som.cpp)
target_include_directories(yamabico_som SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS})
target_link_libraries(yamabico_som yamabico_sonar ${rosbag_storage_LIBRARIES} ${catkin_LIBRARIES} ${OpenCV_LIBS}
                      nlohmann_json::nlohmann_json)
add_dependencies(yamabico_som ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_compile_definitions(yamabico_som PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(yamabico_bench_som src/tools/bench_som.cpp)
target_link_libraries(yamabico_bench_som yamabico_sonar nlohmann_json::nlohmann_json)
# The benchmark runs MiniSom through this script; it looks for it next to itself, then in the source tree.
target_compile_definitions(yamabico_bench_som PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

install(TARGETS yamabico_sonar yamabico_sonar_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
yamabico_install_programs(sonar_quantizer yamabico_som yamabico_bench_som)
catkin_install_python(PROGRAMS scripts/som_minisom_bench.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- tests ----------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  foreach(t kohonen_map kohonen_io sonar_state)
    yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_sonar)
  endforeach()

  find_package(rostest REQUIRED)
  add_rostest_gtest(test_quantizer_ros test/ros/quantizer.test test/ros/test_quantizer.cpp)
  target_link_libraries(test_quantizer_ros yamabico_sonar_ros ${catkin_LIBRARIES})
  target_compile_definitions(test_quantizer_ros PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_quantizer_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} sonar_quantizer)
endif()
