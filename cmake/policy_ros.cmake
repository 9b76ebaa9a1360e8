# The q_policy node (issue 5, ROS side): PolicyAgent + PolicyRos over the learning core, its main,
# and its tests (a unit test of the ordering logic, rostests of the node and of the lockstep graph).
add_library(yamabico_policy_ros src/ros/policy_ros.cpp)
target_link_libraries(yamabico_policy_ros PUBLIC yamabico_learning yamabico_ros_common ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
add_dependencies(yamabico_policy_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(q_policy src/nodes/q_policy_node.cpp)
target_link_libraries(q_policy yamabico_policy_ros)

install(TARGETS yamabico_policy_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
yamabico_install_programs(q_policy)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The node alone against a fake state stream; bad policies refused.
  add_rostest_gtest(test_policy_node test/ros/policy_node.test test/ros/test_policy_node.cpp)
  target_link_libraries(test_policy_node yamabico_policy_ros ${catkin_LIBRARIES})
  add_dependencies(test_policy_node ${${PROJECT_NAME}_EXPORTED_TARGETS} q_policy)
  # Learning through the lockstep graph gives the in-process trainer's table.
  add_rostest_gtest(test_equivalence test/ros/train_equivalence.test test/ros/test_equivalence.cpp)
  target_link_libraries(test_equivalence yamabico_policy_ros ${catkin_LIBRARIES})
  add_dependencies(test_equivalence ${${PROJECT_NAME}_EXPORTED_TARGETS} q_policy yamabico_sim target_tracker sonar_quantizer)
  add_rostest(test/ros/train_equivalence_onestep.test DEPENDENCIES test_equivalence)
endif()
