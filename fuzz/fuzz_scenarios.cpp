// libFuzzer target of the scenario file reader (sim/scenario.h loadScenarios: YAML, each entry parsed
// by scenarioFromYaml and validated against the simulator's field).
//
// Besides memory safety (ASan, UBSan), each input checks the reader's promises:
//  1. it returns, or throws sim::ScenarioError (nothing else: no YAML::Exception, no std::exception
//     of another kind, no abort);
//  2. every scenario it returns is valid (validateScenario gives no complaint) and finite;
//  3. each one survives a round trip through its YAML form (scenarioToYaml, scenarioFromYaml).
#include <cmath>
#include <string>

#include "fuzz_common.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl::sim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = yamabico_fuzz::scratchDir() + "/scenarios.yaml";
  static const SimConfig config;
  yamabico_fuzz::writeFile(path, data, size);
  std::vector<Scenario> all;
  try {
    all = loadScenarios(path, config);
  } catch (const ScenarioError&) {
    return 0;
  }
  for (const Scenario& s : all) {
    yamabico_fuzz::check(validateScenario(s, config).empty(), "a loaded scenario is valid");
    yamabico_fuzz::check(std::isfinite(s.robot.x) && std::isfinite(s.robot.y) && std::isfinite(s.robot.theta) &&
                             std::isfinite(s.target_x) && std::isfinite(s.target_y),
                         "a loaded scenario is finite");
    const Scenario back = scenarioFromYaml(scenarioToYaml(s), "round trip");
    yamabico_fuzz::check(back == s, "a loaded scenario survives its YAML round trip");
  }
  return 0;
}
