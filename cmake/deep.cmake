# The deep Q-learner (ROS-free, learning/deep/). Two libraries, so that only training links libtorch:
#  - yamabico_deep_core: the observation encoder, the replay memory, the plain C++ forward pass, the model
#    file, the deep policy directory and its Controller (what evaluating and acting need);
#  - yamabico_deep: the libtorch learner and the trainer.
find_package(Torch REQUIRED CONFIG)  # Debian's libtorch-dev: /usr/lib/x86_64-linux-gnu/cmake/Torch

add_library(yamabico_deep_core
  src/learning/deep/deep_config.cpp
  src/learning/deep/deep_env.cpp
  src/learning/deep/deep_policy.cpp
  src/learning/deep/deep_setup.cpp
  src/learning/deep/model_file.cpp
  src/learning/deep/observation_encoder.cpp
  src/learning/deep/q_function.cpp
  src/learning/deep/replay.cpp)
target_link_libraries(yamabico_deep_core PUBLIC yamabico_learning)
# The forward pass's inner loop is vectorised only from -O3 on (gcc 12's -O2 leaves it scalar: 4 times slower).
set_source_files_properties(src/learning/deep/q_function.cpp PROPERTIES COMPILE_OPTIONS -O3)

add_library(yamabico_deep
  src/learning/deep/dqn_learner.cpp
  src/learning/deep/deep_trainer.cpp)
target_link_libraries(yamabico_deep PUBLIC yamabico_deep_core PRIVATE torch ${CMAKE_DL_LIBS})
install(TARGETS yamabico_deep_core yamabico_deep
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

add_executable(yamabico_train_deep src/tools/train_deep.cpp)
target_link_libraries(yamabico_train_deep yamabico_deep)
add_executable(yamabico_evaluate_deep src/tools/evaluate_deep.cpp)
target_link_libraries(yamabico_evaluate_deep yamabico_deep_core)
add_executable(yamabico_bench_deep src/tools/bench_deep.cpp)
target_link_libraries(yamabico_bench_deep yamabico_deep)
foreach(tool train_deep evaluate_deep bench_deep)
  target_compile_definitions(yamabico_${tool} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  yamabico_install_programs(yamabico_${tool})
endforeach()

yamabico_add_gtest(test_deep_core test/unit/test_deep_core.cpp yamabico_deep_core)
yamabico_add_gtest(test_deep_learner test/unit/test_deep_learner.cpp yamabico_deep)
