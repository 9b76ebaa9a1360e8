# The deep Q-learner (learning/deep/). Its acting side (the observation encoder, the replay memory, the plain
# C++ forward pass, the model file, the "deep" policy kind) is part of yamabico_learning (cmake/learning.cmake),
# so that every program that loads a policy knows the kind; only training links libtorch: yamabico_deep (the
# libtorch learner and the trainer), linked by `./yamabico train` (--learner deep) and bench deep.
find_package(Torch REQUIRED CONFIG)  # Debian's libtorch-dev: /usr/lib/x86_64-linux-gnu/cmake/Torch
# The forward pass's inner loop is vectorised only from -O3 on (gcc 12's -O2 leaves it scalar: 4 times slower).
set_source_files_properties(src/learning/deep/q_function.cpp PROPERTIES COMPILE_OPTIONS -O3)

yamabico_add_core_library(yamabico_deep src/learning/deep/dqn_learner.cpp src/learning/deep/deep_trainer.cpp
                          LIBS yamabico_learning)
target_link_libraries(yamabico_deep PRIVATE torch ${CMAKE_DL_LIBS})
target_link_libraries(yamabico_train yamabico_deep)
yamabico_add_program(yamabico_bench_deep src/tools/bench_deep.cpp yamabico_deep)

# The encoder, replay, forward pass, model file, policy directory and the kind's loader (no libtorch); the
# learner's multi-step targets, target network, determinism and the trainer.
yamabico_add_gtest(test_deep_core test/unit/test_deep_core.cpp yamabico_learning)
yamabico_add_gtest(test_deep_policy_dir test/unit/test_deep_policy_dir.cpp yamabico_learning)
yamabico_add_gtest(test_deep_learner test/unit/test_deep_learner.cpp yamabico_deep)
# The shipped deep policy through the node graph, scenario by scenario as evaluate (the table's test script).
yamabico_add_rostest(test/ros/shipped_deep_policy.test NEEDS ${YAMABICO_GRAPH} yamabico_evaluate)
