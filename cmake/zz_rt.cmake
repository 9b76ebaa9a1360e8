# The real-time control loop and its faults (issue 7, helper rt): ./yamabico bench ros, the rostest of
# stale / out-of-order messages, clock jumps back and q_policy's deadline accounting.
catkin_install_python(PROGRAMS scripts/yamabico_bench_ros DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_rt_faults test/ros/rt_faults.test test/ros/test_rt_faults.cpp)
  target_link_libraries(test_rt_faults ${catkin_LIBRARIES})
  add_dependencies(test_rt_faults ${${PROJECT_NAME}_EXPORTED_TARGETS} q_policy target_tracker sonar_quantizer)
endif()


# The four nodelets of launch/sim_nodelets.launch in one manager run the loop.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/ros/sim_nodelets.test DEPENDENCIES yamabico_sim_ros yamabico_policy_ros yamabico_tracker_ros yamabico_sonar_ros)
endif()
