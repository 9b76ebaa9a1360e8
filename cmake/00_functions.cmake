# Helpers shared by the other cmake/*.cmake parts (this file sorts first).

# yamabico_add_gtest(NAME SOURCE LIBS...): a core unit test (plain gtest, no ROS master), run by
# `colcon test`. Debian's catkin does not link gtest_main, so it is added here.
function(yamabico_add_gtest name source)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${source})
    if(TARGET ${name})
      target_link_libraries(${name} ${ARGN} ${GTEST_MAIN_LIBRARIES} gtest_main)
    endif()
  endif()
endfunction()

# yamabico_install_tools(TARGETS...): command-line tools behind ./yamabico and nodes.
function(yamabico_install_programs)
  install(TARGETS ${ARGN} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()
