#include "yamabico_rl/learning/train_setup.h"

#include "yamabico_rl/common/yaml_params.h"

namespace yamabico_rl {
namespace learning {

TrainSetup loadTrainSetup(const std::string& dir, const std::string& train_yaml) {
  TrainSetup s;
  loadYamlParams(dir + "/sim.yaml", s.sim);
  s.sim.check();
  loadYamlParams(dir + "/tracker.yaml", s.tracker);
  loadYamlParams(dir + "/quantizer.yaml", s.quantizer, /*allow_unknown=*/true);
  loadYamlParams(dir + "/som.yaml", s.som);
  s.som.check();
  loadYamlParams(train_yaml, s.train);
  return s;
}

std::string trainSetupToYaml(TrainSetup s) {
  YAML::Node root(YAML::NodeType::Map);
  root["sim"] = configToYaml(s.sim);
  root["tracker"] = configToYaml(s.tracker);
  root["quantizer"] = configToYaml(s.quantizer);
  root["som"] = configToYaml(s.som);
  root["train"] = configToYaml(s.train);
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << root;
  return std::string("# The configuration this policy was trained under (written by ./yamabico train).\n") + em.c_str() + "\n";
}

TrainSetup trainSetupFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": " + e.what());
  }
  TrainSetup s;
  readYamlParams(root["sim"], s.sim, source + " [sim]");
  readYamlParams(root["tracker"], s.tracker, source + " [tracker]");
  readYamlParams(root["quantizer"], s.quantizer, source + " [quantizer]");
  readYamlParams(root["som"], s.som, source + " [som]");
  readYamlParams(root["train"], s.train, source + " [train]");
  return s;
}

PolicyWithSetup loadPolicyWithSetup(const std::string& dir, const std::string& config_dir,
                                    const PolicyExpectation& expect) {
  PolicyWithSetup p;
  p.loaded = loadPolicy(dir, expect);
  if (!p.loaded.config_yaml.empty()) {
    p.setup = trainSetupFromYaml(p.loaded.config_yaml, dir + "/" + kConfigFile);
    p.recorded = true;
  } else if (!config_dir.empty()) {
    p.setup = loadTrainSetup(config_dir, config_dir + "/train.yaml");
  }
  return p;
}

}  // namespace learning
}  // namespace yamabico_rl
