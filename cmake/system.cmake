# The bringups as a whole: the launcher of ./yamabico sim and ./yamabico robot (scripts/yamabico_launch ends the
# launch when a node refuses its configuration), robot.launch's env-loader for remote_host, the benchmarks of
# the whole graph (bench ros, bench soak), and the tests of the running graph and of the launch files.
catkin_install_python(PROGRAMS scripts/yamabico_launch scripts/yamabico_bench_ros scripts/yamabico_bench_soak
                      scripts/yamabico_launch_doc.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# robot.launch names it as $(find yamabico_rl)/scripts/yamabico_env_loader (beside the launch files).
#catkin_lint: ignore_once wrong_bin_install_destination
install(PROGRAMS scripts/yamabico_env_loader DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

set(YAMABICO_GRAPH yamabico_sim target_tracker sonar_quantizer q_policy)
# What rviz shows is published; the sim bringup runs at its rates; nodes killed in the real-time graph come
# back (respawn); roswtf finds no error; the four nodelets of sim_nodelets.launch run the loop; a refused
# file or parameter ends the sim and robot bringups with its message.
yamabico_add_rostest(test/ros/rviz_topics.test NEEDS ${YAMABICO_GRAPH} yamabico_explorer)
yamabico_add_rostest(test/ros/sim_bringup_hz.test NEEDS ${YAMABICO_GRAPH})
yamabico_add_rostest(test/ros/faults_respawn.test NEEDS ${YAMABICO_GRAPH})
yamabico_add_rostest(test/ros/roswtf.test NEEDS yamabico_sim target_tracker sonar_quantizer yamabico_explorer)
yamabico_add_rostest(test/ros/sim_nodelets.test NEEDS yamabico_sim_ros yamabico_policy_ros yamabico_tracker_ros yamabico_sonar_ros)
yamabico_add_rostest(test/ros/config_errors.test NEEDS ${YAMABICO_GRAPH} yamabico_explorer yamabico_base_node yamabico_base_emulator)

# docs/LAUNCH.md is made from the launch files' arguments and kept up to date; every argument has a doc.
yamabico_add_pytest(test_launch_doc test/unit/test_launch_doc.py)
# robot.launch's env-loader for remote_host: sources its workspace, runs the command; named by default.
yamabico_add_pytest(test_env_loader test/unit/test_env_loader.py)
