# Shared by every area: the config-struct and YAML helpers, atomic files and seed streams (yamabico_common,
# ROS-free), and the message conversions of the ROS wrappers (yamabico_ros_common, ros/conversions.h).
file(GLOB YAMABICO_COMMON_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/common/*.cpp)
yamabico_add_core_library(yamabico_common ${YAMABICO_COMMON_SRC} LIBS yaml-cpp nlohmann_json::nlohmann_json)
yamabico_add_ros_library(yamabico_ros_common src/ros/conversions.cpp LIBS yamabico_learning)

# The planar orientation shared by the simulator, the emulator and the base driver (header-only ros/yaw.h).
yamabico_add_gtest(test_yaw test/unit/test_yaw.cpp)
