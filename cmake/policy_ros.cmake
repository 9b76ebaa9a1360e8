# The q_policy node (issue 5, ROS side): PolicyAgent + PolicyRos over the learning core, its main,
# and its tests (a unit test of the ordering logic, rostests of the node and of the lockstep graph).
add_library(yamabico_policy_ros src/ros/policy_ros.cpp)
target_link_libraries(yamabico_policy_ros PUBLIC yamabico_learning ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
add_dependencies(yamabico_policy_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(q_policy src/nodes/q_policy_node.cpp)
target_link_libraries(q_policy yamabico_policy_ros)

install(TARGETS yamabico_policy_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
yamabico_install_programs(q_policy)

if(CATKIN_ENABLE_TESTING)
  # The ordering logic against the in-process trainer, every arrival order (no master).
  yamabico_add_gtest(test_policy_agent test/ros/test_policy_agent.cpp yamabico_policy_ros)
  if(TARGET test_policy_agent)
    target_compile_definitions(test_policy_agent PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
