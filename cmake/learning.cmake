# Q-learning core (ROS-free): state space, Q table, Boltzmann selection, episodes, trainer, policy files.
file(GLOB YAMABICO_LEARNING_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/learning/*.cpp)
add_library(yamabico_learning ${YAMABICO_LEARNING_SRC})
target_link_libraries(yamabico_learning PUBLIC yamabico_sim_core yamabico_vision yamabico_sonar Threads::Threads)
install(TARGETS yamabico_learning
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(tool train evaluate)
  add_executable(yamabico_${tool} src/tools/${tool}.cpp)
  target_link_libraries(yamabico_${tool} yamabico_learning)
  target_compile_definitions(yamabico_${tool} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  yamabico_install_programs(yamabico_${tool})
endforeach()

foreach(t learning trainer online_agent config_profile)
  yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_learning)
  if(TARGET test_${t})
    target_compile_definitions(test_${t} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
