cmake_minimum_required(VERSION 3.16)
project(yamabico_rl)

# Learning and the simulator must run at full speed: never default to an unoptimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "yamabico_rl: no CMAKE_BUILD_TYPE given, using RelWithDebInfo")
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed programs (lib/yamabico_rl/) and libraries (lib/) find the package's libraries without
# LD_LIBRARY_PATH, so a node started by path, by rosrun or by a test's own environment always runs.
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/..")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)
add_compile_options(-Wall -Wextra)

set(YAMABICO_CATKIN_COMPONENTS
  roscpp rospy std_msgs std_srvs sensor_msgs geometry_msgs nav_msgs visualization_msgs
  diagnostic_msgs diagnostic_updater dynamic_reconfigure rosgraph_msgs tf2 tf2_ros
  tf2_geometry_msgs image_transport cv_bridge nodelet pluginlib)
# catkin caches the devel space's environment (build/.../catkin_generated/setup_cached.sh, which the
# tests run under) from a snapshot taken by find_package(catkin), keeping only the paths that exist
# then. In a fresh clone the library and Python directories do not exist yet, and the tests'
# LD_LIBRARY_PATH and PYTHONPATH came out empty (Python tests could not import this package's messages).
if(CATKIN_DEVEL_PREFIX)
  set(_yamabico_devel ${CATKIN_DEVEL_PREFIX})
else()
  set(_yamabico_devel ${CMAKE_BINARY_DIR}/devel)  # catkin's default
endif()
file(MAKE_DIRECTORY ${_yamabico_devel}/lib ${_yamabico_devel}/lib/python3/dist-packages)

find_package(catkin REQUIRED COMPONENTS ${YAMABICO_CATKIN_COMPONENTS} message_generation)
find_package(box2d REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# Every message, service and reconfigure file in its folder is part of the package.
file(GLOB YAMABICO_MSG_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
file(GLOB YAMABICO_SRV_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
file(GLOB YAMABICO_CFG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cfg/*.cfg)
add_message_files(FILES ${YAMABICO_MSG_FILES})
add_service_files(FILES ${YAMABICO_SRV_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)
if(YAMABICO_CFG_FILES)
  generate_dynamic_reconfigure_options(${YAMABICO_CFG_FILES})
endif()

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS ${YAMABICO_CATKIN_COMPONENTS} message_runtime
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

# One cmake/<area>.cmake per part of the package (core libraries, ROS wrappers, tools, tests).
# Targets may refer to each other across parts: CMake resolves them once everything is read.
file(GLOB YAMABICO_CMAKE_PARTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/*.cmake)
list(SORT YAMABICO_CMAKE_PARTS)
# -DYAMABICO_SKIP_PARTS="a;b" leaves parts out (for work on one part while another is broken).
set(YAMABICO_SKIP_PARTS "" CACHE STRING "cmake/<part>.cmake files to leave out")
foreach(part ${YAMABICO_CMAKE_PARTS})
  get_filename_component(part_name ${part} NAME_WE)
  if(part_name IN_LIST YAMABICO_SKIP_PARTS)
    message(STATUS "yamabico_rl: leaving out part ${part_name}")
    continue()
  endif()
  include(${part})
endforeach()

install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(EXISTS ${PROJECT_SOURCE_DIR}/nodelet_plugins.xml)
  install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()
