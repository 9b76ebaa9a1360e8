# Learning: the state space, the policy interface and the Q table, the decision loop, the episode log, the
# trainer, the online agent of q_policy (yamabico_learning, ROS-free); the q_policy node; the tools train,
# evaluate and policy, and the Python tools analyze and policy_search; their tests.
file(GLOB YAMABICO_LEARNING_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/learning/*.cpp)
# The deep policy kind's acting side (no libtorch; its training is yamabico_deep, cmake/deep.cmake).
foreach(f deep_config deep_env deep_policy deep_setup model_file observation_encoder q_function replay)
  list(APPEND YAMABICO_LEARNING_SRC ${PROJECT_SOURCE_DIR}/src/learning/deep/${f}.cpp)
endforeach()
yamabico_add_core_library(yamabico_learning ${YAMABICO_LEARNING_SRC}
                          LIBS yamabico_sim_core yamabico_vision yamabico_sonar Threads::Threads)

yamabico_add_ros_library(yamabico_policy_ros src/ros/policy_ros.cpp LIBS yamabico_learning yamabico_ros_common)
yamabico_add_program(q_policy src/nodes/q_policy_node.cpp yamabico_policy_ros)
# The respawn launch-prefix of q_policy in learn mode: the restarted node resumes from its last save. Beside the
# launch files ($(find yamabico_rl)/scripts/, the source tree's scripts/ uninstalled), not in lib/.
#catkin_lint: ignore_once wrong_bin_install_destination
install(PROGRAMS scripts/q_policy_resume DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

foreach(tool train evaluate policy)
  yamabico_add_program(yamabico_${tool} src/tools/${tool}.cpp yamabico_learning)
endforeach()
# analyze (the greedy action over the state space), policy_search (a better greedy policy nearby?), the
# learning-curve plot, and the policy reader they import from beside themselves.
catkin_install_python(PROGRAMS scripts/yamabico_analyze scripts/yamabico_policy_search scripts/yamabico_plot
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES scripts/yamabico_policy_dir.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

foreach(t learning trainer online_agent online_agent_inputs config_profile)
  yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_learning)
endforeach()
# A child saving a policy and a map in a loop, SIGKILLed at seeded moments; corrupt files refused.
yamabico_add_gtest(test_atomic_kill test/unit/test_atomic_kill.cpp yamabico_learning)
# The code's defaults are the shipped config files' values (every config struct, the nodes' too; no master).
yamabico_add_gtest(test_config_defaults test/unit/test_config_defaults.cpp yamabico_learning yamabico_base ${catkin_LIBRARIES})
# analyze on synthetic policies with known patterns; policy_search on the shipped policy, reproduced by evaluate.
yamabico_add_pytest(test_analyze test/unit/test_analyze.py NEEDS yamabico_policy)
yamabico_add_pytest(test_policy_search test/unit/test_policy_search.py NEEDS yamabico_evaluate yamabico_policy)

# The node against a fake state stream, bad policies refused; learning through the lockstep graph gives the
# in-process trainer's table (Sarsa(lambda) and the one-step rule); stale, out-of-order and late messages,
# clock jumps and the real-time deadline; the shipped policy through the graph, scenario by scenario as
# evaluate; learning through the graph improves the success rate.
yamabico_add_rostest_gtest(test_policy_node test/ros/policy_node.test test/ros/test_policy_node.cpp
                           LIBS yamabico_policy_ros NEEDS q_policy)
yamabico_add_rostest_gtest(test_equivalence test/ros/train_equivalence.test test/ros/test_equivalence.cpp
                           LIBS yamabico_policy_ros NEEDS ${YAMABICO_GRAPH})
yamabico_add_rostest(test/ros/train_equivalence_onestep.test NEEDS test_equivalence)
yamabico_add_rostest_gtest(test_rt_faults test/ros/rt_faults.test test/ros/test_rt_faults.cpp
                           NEEDS q_policy target_tracker sonar_quantizer)
yamabico_add_rostest(test/ros/shipped_policy.test NEEDS ${YAMABICO_GRAPH} yamabico_evaluate)
yamabico_add_rostest(test/ros/train_improves.test NEEDS ${YAMABICO_GRAPH})
