// libFuzzer target of the policy directory reader (learning/policy.h loadPolicy(dir), the public
// function only). The input is split at lines "=====" into q_table.txt, config.yaml and summary.json
// (missing parts: the file is absent); they are written into a directory that also holds the shipped
// policy's Kohonen map (so that a table naming it gets past the map), and loadPolicy reads it.
//
// Besides memory safety (ASan, UBSan) and libFuzzer's memory limit (a header must not make the
// reader allocate what the file cannot fill), each input checks the reader's promises:
//  1. it returns, or throws learning::PolicyError (nothing else);
//  2. a policy it returns has a table of the size its map and the vision states give, with finite values.
#include <cmath>
#include <cstdio>
#include <string>

#include "fuzz_common.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/table_policy.h"

#ifndef YAMABICO_SOURCE_DIR
#error "YAMABICO_SOURCE_DIR (the package's source) is needed for the shipped policy's map"
#endif

using namespace yamabico_rl::learning;

namespace {
const char* const kParts[] = {"q_table.txt", "config.yaml", "summary.json"};
const char* const kMap = "som_85f4c04002c44f9b.map";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = [] {
    const std::string d = yamabico_fuzz::scratchDir() + "/policy";
    const std::string map = yamabico_fuzz::readFile(std::string(YAMABICO_SOURCE_DIR) + "/config/policies/paper/" + kMap);
    yamabico_fuzz::check(!map.empty(), "the shipped policy's map is readable");
    if (std::system(("mkdir -p '" + d + "'").c_str()) != 0) std::abort();
    yamabico_fuzz::writeFile(d + "/" + kMap, reinterpret_cast<const uint8_t*>(map.data()), map.size());
    return d;
  }();
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::string sep = "\n=====\n";
  size_t start = 0;
  for (const char* part : kParts) {
    const std::string path = dir + "/" + part;
    if (start == std::string::npos) {
      std::remove(path.c_str());
      continue;
    }
    const size_t end = in.find(sep, start);
    const std::string text = in.substr(start, end == std::string::npos ? std::string::npos : end - start);
    yamabico_fuzz::writeFile(path, reinterpret_cast<const uint8_t*>(text.data()), text.size());
    start = end == std::string::npos ? std::string::npos : end + sep.size();
  }
  LoadedPolicy p;
  try {
    p = loadPolicy(dir);
  } catch (const PolicyError&) {
    return 0;
  }
  // (a summary naming another table is dropped by the loader, not refused: summary_stale)
  yamabico_fuzz::check(p.policy != nullptr, "a loaded policy is a policy");
  const auto* table = dynamic_cast<const TablePolicy*>(p.policy.get());
  yamabico_fuzz::check(table != nullptr, "a q_table.txt loads as a table");
  const QTable& q = table->table();
  yamabico_fuzz::check(table->map().nodeCount() > 0, "a loaded policy has its map");
  yamabico_fuzz::check(q.actions() == 9, "9 actions");
  yamabico_fuzz::check(q.states() % (table->map().nodeCount() + 128) == 0, "states = vision x (nodes + 128)");
  for (int s = 0; s < q.states(); ++s) {
    for (int a = 0; a < q.actions(); ++a) yamabico_fuzz::check(std::isfinite(q.q(s, a)), "finite values");
  }
  return 0;
}
