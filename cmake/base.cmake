# The RS232C base (docs/PROTOCOL.md): the protocol, frame decoder, serial port, host link and odometry
# (yamabico_base, ROS-free, no simulator), the emulated base over a pty on the core simulator
# (yamabico_base_emulator_core); the yamabico_base driver and yamabico_base_emulator nodes; bench base
# (wheel command published -> frame on the wire, and back); their tests.
yamabico_add_core_library(yamabico_base src/base/protocol.cpp src/base/frame_decoder.cpp src/base/serial_port.cpp
                          src/base/odometry.cpp src/base/host_link.cpp LIBS Threads::Threads)
yamabico_add_core_library(yamabico_base_emulator_core src/base/emulator.cpp LIBS yamabico_base yamabico_sim_core)

yamabico_add_ros_library(yamabico_base_ros src/ros/base_ros.cpp LIBS yamabico_base yamabico_ros_common)
yamabico_add_program(yamabico_base_node src/nodes/yamabico_base_node.cpp yamabico_base_ros)
set_target_properties(yamabico_base_node PROPERTIES OUTPUT_NAME yamabico_base)
yamabico_add_ros_library(yamabico_base_emulator_ros src/ros/base_emulator_ros.cpp
                         LIBS yamabico_base_emulator_core yamabico_ros_common)
yamabico_add_program(yamabico_base_emulator src/nodes/yamabico_base_emulator_node.cpp yamabico_base_emulator_ros)
yamabico_add_program(yamabico_bench_base src/tools/bench_base.cpp yamabico_base yamabico_common ${catkin_LIBRARIES}
                     nlohmann_json::nlohmann_json)

# Protocol round trips and the document's examples, decoder faults, the reading rules on a made-up clock,
# the host side against the emulator core through a real pseudo-terminal.
foreach(t protocol decoder readings)
  yamabico_add_gtest(test_base_${t} test/unit/test_base_${t}.cpp yamabico_base)
endforeach()
yamabico_add_gtest(test_base_link test/unit/test_base_link.cpp yamabico_base_emulator_core)

# The driver against the emulator: the watchdogs, faults, reconnection, the motors switch, and the whole
# robot bringup (emulate:=true) reaching the target with the shipped policy.
foreach(t watchdog faults reconnect motors)
  yamabico_add_rostest_gtest(test_base_${t} test/ros/base_${t}.test test/ros/test_base_${t}.cpp
                             NEEDS yamabico_base_node yamabico_base_emulator)
endforeach()
if(CATKIN_ENABLE_TESTING)
  target_link_libraries(test_base_faults yamabico_ros_common yamabico_sim_core)  # reset_random against the generator
endif()
yamabico_add_rostest_gtest(test_base_policy test/ros/base_policy.test test/ros/test_base_policy.cpp
                           NEEDS yamabico_base_node yamabico_base_emulator q_policy target_tracker sonar_quantizer)
# Learning continued from the shipped policy over the same path, saved and loadable.
yamabico_add_rostest(test/ros/base_learn.test
                     NEEDS yamabico_base_node yamabico_base_emulator q_policy target_tracker sonar_quantizer yamabico_evaluate)
