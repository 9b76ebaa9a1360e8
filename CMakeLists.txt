cmake_minimum_required(VERSION 3.16)
project(yamabico_rl)
# ./yamabico (the package's entry point) and fuzz/run (behind ./yamabico fuzz) run from the source tree.
#catkin_lint: ignore uninstalled_script[script=yamabico] uninstalled_script[script=fuzz/run]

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

# Every message and service file in its folder is part of the package; the target_tracker's reconfigure file.
file(GLOB YAMABICO_MSG_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
file(GLOB YAMABICO_SRV_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
add_message_files(FILES ${YAMABICO_MSG_FILES})
add_service_files(FILES ${YAMABICO_SRV_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)
generate_dynamic_reconfigure_options(cfg/Tracker.cfg)

catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS ${YAMABICO_CATKIN_COMPONENTS} message_runtime
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

# One cmake/<area>.cmake per area of the package, each with its libraries, nodes, tools and tests. Targets
# may refer to each other across areas: CMake resolves them once everything is read. The fuzz targets come
# first: with -DYAMABICO_FUZZ=ON they instrument the libraries declared after them.
set(YAMABICO_GRAPH yamabico_sim target_tracker sonar_quantizer q_policy)  # the nodes of the control loop
include(cmake/functions.cmake)
include(cmake/fuzz.cmake)
include(cmake/common.cmake)
include(cmake/sim.cmake)
include(cmake/vision.cmake)
include(cmake/camera.cmake)
include(cmake/sonar.cmake)
include(cmake/learning.cmake)
include(cmake/deep.cmake)
include(cmake/python.cmake)
include(cmake/base.cmake)
include(cmake/system.cmake)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
