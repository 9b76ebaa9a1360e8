# The simulator: the Box2D world, wheels, sonar ring, camera renderer and scenarios (yamabico_sim_core,
# ROS-free); the yamabico_sim node and the yamabico_explorer node (the paper's exploration phase); the tools
# scene, scenarios, explore, bench sim and urdf; their tests.
file(GLOB YAMABICO_SIM_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim/*.cpp)
yamabico_add_core_library(yamabico_sim_core ${YAMABICO_SIM_SRC} LIBS yamabico_common box2d::box2d ${OpenCV_LIBS} yaml-cpp)

yamabico_add_ros_library(yamabico_sim_ros src/ros/sim_ros.cpp LIBS yamabico_ros_common yamabico_sim_core)
yamabico_add_program(yamabico_sim src/nodes/yamabico_sim_node.cpp yamabico_sim_ros)
yamabico_add_ros_library(yamabico_explorer_ros src/ros/explorer_ros.cpp LIBS yamabico_sim_core yamabico_sonar)
yamabico_add_program(yamabico_explorer src/nodes/explorer_node.cpp yamabico_explorer_ros)

foreach(tool scenarios bench_sim urdf)
  yamabico_add_program(yamabico_${tool} src/tools/${tool}.cpp yamabico_sim_core)
endforeach()
yamabico_add_program(yamabico_explore src/tools/explore.cpp yamabico_sim_core yamabico_sonar)
yamabico_add_program(yamabico_scene src/tools/scene.cpp yamabico_learning)

foreach(t world sonar_model sonar_echoes camera_model scenario sim_config)
  yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_sim_core)
endforeach()

yamabico_add_rostest_gtest(test_sim_node test/ros/sim_node.test test/ros/test_sim_node.cpp NEEDS yamabico_sim)
yamabico_add_rostest_gtest(test_lockstep test/ros/lockstep.test test/ros/test_lockstep.cpp NEEDS yamabico_sim)
yamabico_add_rostest(test/ros/sim_hz.test NEEDS yamabico_sim)
yamabico_add_rostest(test/ros/explorer.test NEEDS yamabico_explorer)
