# Sonar: the Kohonen map, its training and files, exploration data and the zone split (yamabico_sonar,
# ROS-free); the sonar_quantizer node (and nodelet); the tools som and bench som (MiniSom beside it); tests.
file(GLOB YAMABICO_SONAR_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sonar/*.cpp)
yamabico_add_core_library(yamabico_sonar ${YAMABICO_SONAR_SRC} LIBS yamabico_common yaml-cpp)

# (learning: the node may run the map a policy directory names)
yamabico_add_ros_library(yamabico_sonar_ros src/ros/quantizer_ros.cpp LIBS yamabico_sonar yamabico_learning yamabico_ros_common)
yamabico_add_program(sonar_quantizer src/nodes/sonar_quantizer_node.cpp yamabico_sonar_ros)

find_package(rosbag_storage REQUIRED)
yamabico_add_program(yamabico_som src/tools/som.cpp yamabico_sonar ${rosbag_storage_LIBRARIES} ${catkin_LIBRARIES}
                     ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(yamabico_som SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS})
# The benchmark runs MiniSom through this script; it looks for it next to itself, then in the source tree.
yamabico_add_program(yamabico_bench_som src/tools/bench_som.cpp yamabico_sonar nlohmann_json::nlohmann_json)
catkin_install_python(PROGRAMS scripts/som_minisom_bench.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

foreach(t kohonen_map kohonen_io sonar_state)
  yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_sonar)
endforeach()
yamabico_add_rostest_gtest(test_quantizer_ros test/ros/quantizer.test test/ros/test_quantizer.cpp
                           LIBS yamabico_sonar_ros NEEDS sonar_quantizer)
