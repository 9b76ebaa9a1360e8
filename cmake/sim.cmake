# Core simulator (ROS-free): Box2D world, wheels, sonar ring, camera renderer, scenarios.
file(GLOB YAMABICO_COMMON_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/common/*.cpp)
add_library(yamabico_common ${YAMABICO_COMMON_SRC})
target_link_libraries(yamabico_common PUBLIC yaml-cpp nlohmann_json::nlohmann_json)

file(GLOB YAMABICO_SIM_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim/*.cpp)
add_library(yamabico_sim_core ${YAMABICO_SIM_SRC})
target_link_libraries(yamabico_sim_core PUBLIC yamabico_common box2d::box2d ${OpenCV_LIBS} yaml-cpp)

install(TARGETS yamabico_common yamabico_sim_core
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

foreach(t world sonar_model sonar_echoes camera_model scenario sim_config)
  if(EXISTS ${PROJECT_SOURCE_DIR}/test/unit/test_${t}.cpp)
    yamabico_add_gtest(test_${t} test/unit/test_${t}.cpp yamabico_sim_core)
  endif()
endforeach()
