# libFuzzer targets of every reader of a user's file and of the base's frame decoder (fuzz/README.md;
# `./yamabico fuzz TARGET`). With -DYAMABICO_FUZZ=ON (clang; not the default build) every library of the package
# is instrumented for coverage and with AddressSanitizer + UndefinedBehaviorSanitizer (CMakeLists.txt includes
# this file before the areas, so their libraries get the flags), and each target is a fuzzer. In the normal build
# each target is a gtest that replays its committed corpus (fuzz/replay.cpp).
option(YAMABICO_FUZZ "Build the libFuzzer targets of the file readers and the frame decoder (needs clang)" OFF)
if(YAMABICO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "YAMABICO_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# yamabico_fuzz_target(NAME LIB): fuzz/fuzz_NAME.cpp against the library that holds the reader.
function(yamabico_fuzz_target name lib)
  if(YAMABICO_FUZZ)
    add_executable(fuzz_${name} fuzz/fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} ${lib})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  elseif(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(test_fuzz_corpus_${name} fuzz/replay.cpp fuzz/fuzz_${name}.cpp)
    target_link_libraries(test_fuzz_corpus_${name} ${lib} ${GTEST_MAIN_LIBRARIES} gtest_main)
    target_compile_definitions(test_fuzz_corpus_${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               YAMABICO_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus/${name}")
  endif()
endfunction()

yamabico_fuzz_target(scenarios yamabico_sim_core)
yamabico_fuzz_target(som_file yamabico_sonar)
yamabico_fuzz_target(exploration_csv yamabico_sonar)
yamabico_fuzz_target(policy_dir yamabico_learning)
yamabico_fuzz_target(base_decoder yamabico_base)
yamabico_fuzz_target(deep_model yamabico_learning)
