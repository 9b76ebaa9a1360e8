# The RS232C base (issue 6): protocol core (ROS-free), the base emulator core, the yamabico_base
# driver node, the yamabico_base_emulator node, the latency benchmark, tests, and the decoder's
# fuzz target (-DYAMABICO_FUZZ=ON with clang; not in the default build).

# Protocol, decoder, serial port, host side: no ROS, no simulator.
add_library(yamabico_base src/base/protocol.cpp src/base/frame_decoder.cpp src/base/serial_port.cpp
            src/base/odometry.cpp src/base/host_link.cpp)
target_link_libraries(yamabico_base PUBLIC Threads::Threads)

# The emulated base: the protocol's base side over a pty, driving the core simulator.
add_library(yamabico_base_emulator_core src/base/emulator.cpp)
target_link_libraries(yamabico_base_emulator_core PUBLIC yamabico_base yamabico_sim_core)

install(TARGETS yamabico_base yamabico_base_emulator_core
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# ROS wrappers and nodes.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/ros/base_ros.cpp)
  add_library(yamabico_base_ros src/ros/base_ros.cpp)
  target_link_libraries(yamabico_base_ros yamabico_base yamabico_ros_common ${catkin_LIBRARIES})
  add_dependencies(yamabico_base_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  add_executable(yamabico_base_node src/nodes/yamabico_base_node.cpp)
  set_target_properties(yamabico_base_node PROPERTIES OUTPUT_NAME yamabico_base)
  target_link_libraries(yamabico_base_node yamabico_base_ros)

  add_library(yamabico_base_emulator_ros src/ros/base_emulator_ros.cpp)
  target_link_libraries(yamabico_base_emulator_ros yamabico_base_emulator_core yamabico_ros_common ${catkin_LIBRARIES})
  add_dependencies(yamabico_base_emulator_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  add_executable(yamabico_base_emulator src/nodes/yamabico_base_emulator_node.cpp)
  target_link_libraries(yamabico_base_emulator yamabico_base_emulator_ros)

  # ./yamabico bench base: wheel command published -> frame on the wire (and back), JSON.
  add_executable(yamabico_bench_base src/tools/bench_base.cpp)
  target_link_libraries(yamabico_bench_base yamabico_base yamabico_common ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
  add_dependencies(yamabico_bench_base ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  target_compile_definitions(yamabico_bench_base PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  install(TARGETS yamabico_base_ros yamabico_base_emulator_ros
          LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
          ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  yamabico_install_programs(yamabico_base_node yamabico_base_emulator yamabico_bench_base)
endif()

# Unit tests (no master): protocol round trips, the document's examples, decoder faults, the host
# side against the emulator core through a real pseudo-terminal.
yamabico_add_gtest(test_base_protocol test/unit/test_base_protocol.cpp yamabico_base)
yamabico_add_gtest(test_base_decoder test/unit/test_base_decoder.cpp yamabico_base)
yamabico_add_gtest(test_base_link test/unit/test_base_link.cpp yamabico_base_emulator_core)
yamabico_add_gtest(test_base_readings test/unit/test_base_readings.cpp yamabico_base)
foreach(t test_base_protocol test_base_decoder test_base_link)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()

# Node tests against the emulator (rostest).
if(CATKIN_ENABLE_TESTING AND TARGET yamabico_base_node)
  find_package(rostest REQUIRED)
  foreach(t watchdog faults reconnect motors)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/base_${t}.test)
      add_rostest_gtest(test_base_${t} test/ros/base_${t}.test test/ros/test_base_${t}.cpp)
      target_link_libraries(test_base_${t} ${catkin_LIBRARIES})
      add_dependencies(test_base_${t} ${${PROJECT_NAME}_EXPORTED_TARGETS} yamabico_base_node yamabico_base_emulator)
    endif()
  endforeach()
  # base_faults also checks reset_random against the scenario generator (sim core, message conversions).
  if(TARGET test_base_faults)
    target_link_libraries(test_base_faults yamabico_ros_common yamabico_sim_core)
  endif()
  # The whole bringup against the emulator reaches the target: needs the shipped policy.
  if(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/base_policy.test AND EXISTS ${PROJECT_SOURCE_DIR}/config/policies/default/q_table.txt)
    add_rostest_gtest(test_base_policy test/ros/base_policy.test test/ros/test_base_policy.cpp)
    target_link_libraries(test_base_policy ${catkin_LIBRARIES})
    add_dependencies(test_base_policy ${${PROJECT_NAME}_EXPORTED_TARGETS} yamabico_base_node yamabico_base_emulator
                     q_policy target_tracker sonar_quantizer)
    # Learning continued from the shipped policy over the same path, saved and loadable.
    add_rostest(test/ros/base_learn.test DEPENDENCIES yamabico_base_node yamabico_base_emulator q_policy target_tracker
                sonar_quantizer yamabico_evaluate)
  elseif(EXISTS ${PROJECT_SOURCE_DIR}/test/ros/base_policy.test)
    message(STATUS "yamabico_rl: test_base_policy left out: no config/policies/default yet")
    # Built anyway, to run by hand with another policy: rostest yamabico_rl base_policy.test policy:=DIR
    add_executable(test_base_policy test/ros/test_base_policy.cpp)
    target_link_libraries(test_base_policy ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(test_base_policy ${${PROJECT_NAME}_EXPORTED_TARGETS})
    set_target_properties(test_base_policy PROPERTIES EXCLUDE_FROM_ALL TRUE)
  endif()
endif()

# Fuzz target of the frame decoder (YAMABICO_FUZZ: cmake/00_fuzz.cmake; ./yamabico fuzz base_decoder).
if(YAMABICO_FUZZ)
  add_executable(fuzz_base_decoder fuzz/fuzz_base_decoder.cpp src/base/protocol.cpp src/base/frame_decoder.cpp)
  target_compile_options(fuzz_base_decoder PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(fuzz_base_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
