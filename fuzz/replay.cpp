// The fuzz targets in the normal build and test run: each target (fuzz/fuzz_NAME.cpp, compiled with the
// package's compiler, without libFuzzer) gets every input of its committed corpus fuzz/corpus/NAME, the seeds
// and the regression inputs of what fuzzing found. A broken promise of a reader aborts, and the test fails;
// so the targets keep building and the corpus keeps passing between fuzzing runs (./yamabico fuzz).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

TEST(FuzzCorpus, EveryCommittedInputKeepsTheReadersPromises) {
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(YAMABICO_FUZZ_CORPUS)) {
    if (e.is_regular_file()) inputs.push_back(e.path());
  }
  std::sort(inputs.begin(), inputs.end());
  ASSERT_FALSE(inputs.empty()) << "no corpus in " << YAMABICO_FUZZ_CORPUS;
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(p.string());
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}
