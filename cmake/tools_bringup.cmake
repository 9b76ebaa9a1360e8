# The bringups' launcher (scripts/yamabico_launch: roslaunch that ends the launch when a node refuses
# its configuration, run by ./yamabico sim and ./yamabico robot), its rostest, and the soak of the
# whole graph (./yamabico bench soak).
catkin_install_python(PROGRAMS scripts/yamabico_launch scripts/yamabico_bench_soak DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING AND TARGET yamabico_sim AND TARGET yamabico_base_node)
  find_package(rostest REQUIRED)
  add_rostest(test/ros/config_errors.test DEPENDENCIES yamabico_sim yamabico_explorer target_tracker sonar_quantizer
              q_policy yamabico_base_node yamabico_base_emulator)
endif()
