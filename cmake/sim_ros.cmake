# ROS wrappers and nodes of the simulator.
add_library(yamabico_ros_common src/ros/conversions.cpp)
target_link_libraries(yamabico_ros_common yamabico_sim_core ${catkin_LIBRARIES})
add_dependencies(yamabico_ros_common ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_library(yamabico_sim_ros src/ros/sim_ros.cpp)
target_link_libraries(yamabico_sim_ros yamabico_ros_common yamabico_sim_core ${catkin_LIBRARIES})
add_dependencies(yamabico_sim_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(yamabico_sim src/nodes/yamabico_sim_node.cpp)
target_link_libraries(yamabico_sim yamabico_sim_ros)

add_library(yamabico_explorer_ros src/ros/explorer_ros.cpp)
target_link_libraries(yamabico_explorer_ros yamabico_sim_core yamabico_sonar ${catkin_LIBRARIES})
add_dependencies(yamabico_explorer_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
add_executable(yamabico_explorer src/nodes/explorer_node.cpp)
target_link_libraries(yamabico_explorer yamabico_explorer_ros)

install(TARGETS yamabico_ros_common yamabico_sim_ros yamabico_explorer_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
yamabico_install_programs(yamabico_sim yamabico_explorer)

catkin_install_python(PROGRAMS scripts/yamabico_plot DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The planar orientation shared by the simulator, the emulator and the base driver (header-only).
yamabico_add_gtest(test_yaw test/unit/test_yaw.cpp)
