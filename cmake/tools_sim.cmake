# Command-line tools behind ./yamabico that use the simulator core (no ROS).
foreach(tool scene scenarios explore bench_sim)
  add_executable(yamabico_${tool} src/tools/${tool}.cpp)
  target_link_libraries(yamabico_${tool} yamabico_sim_core)
  target_compile_definitions(yamabico_${tool} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  yamabico_install_programs(yamabico_${tool})
endforeach()
