# Integration tests of the simulator node (rostest).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_sim_node test/ros/sim_node.test test/ros/test_sim_node.cpp)
  target_link_libraries(test_sim_node ${catkin_LIBRARIES})
  add_dependencies(test_sim_node ${${PROJECT_NAME}_EXPORTED_TARGETS} yamabico_sim)
  add_rostest_gtest(test_lockstep test/ros/lockstep.test test/ros/test_lockstep.cpp)
  target_link_libraries(test_lockstep ${catkin_LIBRARIES})
  add_dependencies(test_lockstep ${${PROJECT_NAME}_EXPORTED_TARGETS} yamabico_sim)
  add_rostest(test/ros/sim_hz.test DEPENDENCIES yamabico_sim)
  add_rostest(test/ros/explorer.test DEPENDENCIES yamabico_explorer)
endif()

if(CATKIN_ENABLE_TESTING)
  add_rostest(test/ros/rviz_topics.test DEPENDENCIES yamabico_sim yamabico_explorer target_tracker sonar_quantizer q_policy)
  add_rostest(test/ros/sim_bringup_hz.test DEPENDENCIES yamabico_sim target_tracker sonar_quantizer q_policy)
endif()

# The shipped policy through the lockstep graph, scenario by scenario against the in-process evaluation.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/ros/shipped_policy.test DEPENDENCIES yamabico_sim target_tracker sonar_quantizer q_policy yamabico_evaluate)
endif()

# Learning through the lockstep graph improves the success rate.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/ros/train_improves.test DEPENDENCIES yamabico_sim target_tracker sonar_quantizer q_policy)
endif()
