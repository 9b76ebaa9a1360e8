# Helpers of the area files (cmake/<area>.cmake), so that each target is declared in one line or two.

# yamabico_add_ros_library(NAME SOURCES... LIBS libs...): a ROS wrapper library (it includes the package's
# generated messages), installed.
function(yamabico_add_ros_library name)
  cmake_parse_arguments(A "" "" "LIBS" ${ARGN})
  add_library(${name} ${A_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PUBLIC ${A_LIBS} ${catkin_LIBRARIES})
  add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  install(TARGETS ${name} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# yamabico_add_core_library(NAME SOURCES... LIBS libs...): a ROS-free core library, installed.
function(yamabico_add_core_library name)
  cmake_parse_arguments(A "" "" "LIBS" ${ARGN})
  add_library(${name} ${A_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PUBLIC ${A_LIBS})
  install(TARGETS ${name} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# yamabico_add_program(NAME SOURCE LIBS...): a node or a tool behind ./yamabico, installed into lib/yamabico_rl.
# The tools find the source tree's config/ through YAMABICO_SOURCE_DIR when they run uninstalled.
function(yamabico_add_program name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} ${ARGN})
  add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  target_compile_definitions(${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# yamabico_add_gtest(NAME SOURCE LIBS...): a unit test (plain gtest, no ROS master), run by `colcon test`.
# Debian's catkin does not link gtest_main, so it is added here; YAMABICO_SOURCE_DIR names the source tree.
function(yamabico_add_gtest name source)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${source})
    target_link_libraries(${name} ${ARGN} ${GTEST_MAIN_LIBRARIES} gtest_main)
    add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS})
    target_compile_definitions(${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# yamabico_add_rostest_gtest(NAME LAUNCH SOURCE [LIBS libs...] [NEEDS targets...]): an integration test,
# the gtest NAME started by rostest with LAUNCH; NEEDS are the nodes the launch file runs.
function(yamabico_add_rostest_gtest name launch source)
  cmake_parse_arguments(A "" "" "LIBS;NEEDS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    add_rostest_gtest(${name} ${launch} ${source})
    target_link_libraries(${name} ${A_LIBS} ${catkin_LIBRARIES})
    add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${A_NEEDS})
    target_compile_definitions(${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

# yamabico_add_rostest(LAUNCH NEEDS targets...): a rostest whose test node is a script.
function(yamabico_add_rostest launch)
  cmake_parse_arguments(A "" "" "NEEDS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    add_rostest(${launch} DEPENDENCIES ${A_NEEDS})
  endif()
endfunction()

# yamabico_add_pytest(NAME FILE [NEEDS programs...]): a plain pytest run (Debian's catkin has no nose), registered
# with ctest through catkin; each needed program is given to the test as $YAMABICO_<PROGRAM> (its devel path).
function(yamabico_add_pytest name file)
  cmake_parse_arguments(A "" "" "NEEDS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    set(env "")
    foreach(p ${A_NEEDS})
      string(REGEX REPLACE "^yamabico_" "" short ${p})
      string(TOUPPER ${short} upper)
      list(APPEND env "YAMABICO_${upper}=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/${p}")
    endforeach()
    list(JOIN env " " env)
    set(deps "")
    if(A_NEEDS)
      set(deps DEPENDENCIES ${A_NEEDS})
    endif()
    catkin_run_tests_target(pytest ${name} pytest-${name}.xml
      COMMAND "/usr/bin/env ${env} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/${file} --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${name}.xml"
      ${deps})
  endif()
endfunction()
