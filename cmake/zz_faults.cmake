# Faults (issue 7): the respawn launch-prefix of q_policy, kill -9 during a save, the kill/respawn
# rostest of the sim graph, and roswtf on the running graph.
install(PROGRAMS scripts/q_policy_resume DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)
# robot.launch's env-loader for remote_host: the workspace's setup.bash, then the command.
install(PROGRAMS scripts/yamabico_env_loader DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

if(CATKIN_ENABLE_TESTING)
  # A child saving a policy and a map in a loop, SIGKILLed at seeded moments; corrupt files refused.
  yamabico_add_gtest(test_atomic_kill test/unit/test_atomic_kill.cpp yamabico_learning yamabico_sonar)

  find_package(rostest REQUIRED)
  # The real-time sim graph with respawn on: tracker, quantizer and policy killed mid-run come back.
  if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/faults_respawn.test)
    add_rostest(test/ros/faults_respawn.test DEPENDENCIES yamabico_sim target_tracker sonar_quantizer q_policy)
  endif()
  # roswtf reports no error for the running sim graph.
  if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/roswtf.test)
    add_rostest(test/ros/roswtf.test DEPENDENCIES yamabico_sim target_tracker sonar_quantizer yamabico_explorer)
  endif()
endif()
