// libFuzzer target of the Kohonen map file reader (sonar/som_file.h loadSomMap; format: docs/SOM.md).
//
// Besides memory safety (ASan, UBSan), each input checks the reader's promises:
//  1. it returns, or throws sonar::SomFileError (nothing else);
//  2. a map it returns has the 7 inputs asked for, at least one node, finite weights;
//  3. the map written again (somMapToString) reads back to the same map.
#include <memory>
#include <string>

#include "fuzz_common.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl::sonar;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = yamabico_fuzz::scratchDir() + "/map.som";
  yamabico_fuzz::writeFile(path, data, size);
  SomFileInfo info;
  std::unique_ptr<KohonenMap> map;
  try {
    map = std::make_unique<KohonenMap>(loadSomMap(path, SomExpectation(), &info));
  } catch (const SomFileError&) {
    return 0;
  }
  yamabico_fuzz::check(map->inputs() == kFrontSonars, "a loaded map has the inputs asked for");
  yamabico_fuzz::check(map->nodeCount() > 0, "a loaded map has nodes");
  const Eigen::MatrixXd w = map->weights();
  yamabico_fuzz::check(w.allFinite(), "finite weights");
  const KohonenMap back = somMapFromString(somMapToString(*map, info), "round trip");
  yamabico_fuzz::check(back.nodeCount() == map->nodeCount(), "round trip keeps the nodes");
  yamabico_fuzz::check(back.weights() == w, "round trip keeps the weights");
  return 0;
}
