# libFuzzer targets of every reader of a user's file (fuzz/README.md; `./yamabico fuzz TARGET`).
# Not in the default build: -DYAMABICO_FUZZ=ON with clang instruments every library of the package
# for coverage and with AddressSanitizer + UndefinedBehaviorSanitizer (this file sorts before the
# areas' files, so their libraries get the flags), and adds one executable per reader.
option(YAMABICO_FUZZ "Build the libFuzzer targets of the file readers and the frame decoder (needs clang)" OFF)
if(YAMABICO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "YAMABICO_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # fuzz_NAME: fuzz/fuzz_NAME.cpp against the library that holds the reader.
  foreach(pair "scenarios:yamabico_sim_core" "som_file:yamabico_sonar" "exploration_csv:yamabico_sonar"
               "policy_dir:yamabico_learning")
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 name)
    list(GET pair 1 lib)
    add_executable(fuzz_${name} fuzz/fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} ${lib})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${name} PRIVATE YAMABICO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
