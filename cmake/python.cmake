# The Python side: the module yamabico_rl._core (pybind11) over the core libraries, and the Python package
# yamabico_rl (python/yamabico_rl/: the Gymnasium environment, the sweep runner, the benchmark) placed
# beside the package's generated messages, in the devel space (where the tests import it) and the install
# space (on PYTHONPATH after `source install/setup.bash`). docs/PYTHON.md.
# FindPython3 first (Debian's /usr/bin/python3, as catkin's PYTHON_EXECUTABLE): pybind11 then uses it.
if(PYTHON_EXECUTABLE AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE ${PYTHON_EXECUTABLE})
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(yamabico_python_core MODULE NO_EXTRAS src/python/module.cpp src/python/env_core.cpp)
target_link_libraries(yamabico_python_core PRIVATE yamabico_learning)
target_compile_definitions(yamabico_python_core PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(yamabico_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}
  INSTALL_RPATH "$ORIGIN/../../..")  # <prefix>/lib/python3/dist-packages/yamabico_rl -> <prefix>/lib
install(TARGETS yamabico_python_core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

file(GLOB YAMABICO_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/yamabico_rl/*.py)
set(_yamabico_python_devel "")
foreach(src ${YAMABICO_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  set(dst ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}/${name})
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst} DEPENDS ${src})
  list(APPEND _yamabico_python_devel ${dst})
endforeach()
add_custom_target(yamabico_python_sources ALL DEPENDS ${_yamabico_python_devel})
install(FILES ${YAMABICO_PYTHON_SOURCES} DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The Python tests run in the venv of ./yamabico python (made on first use: about 2 minutes).
  set(_yamabico_venv ${CMAKE_BINARY_DIR}/python_venv)
  foreach(t python_env python_sweep)
    catkin_run_tests_target(pytest test_${t} pytest-test_${t}.xml
      COMMAND "/usr/bin/env YAMABICO_BIN=${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION} ${PROJECT_SOURCE_DIR}/scripts/yamabico_venv ${_yamabico_venv} -- -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit/test_${t}.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-test_${t}.xml"
      DEPENDENCIES yamabico_python_core yamabico_python_sources yamabico_train yamabico_evaluate yamabico_scenarios)
  endforeach()
endif()
