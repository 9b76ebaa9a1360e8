#include "yamabico_rl/learning/deep/deep_setup.h"

#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/trainer.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

DeepSetup loadDeepSetup(const std::string& dir, const std::string& deep_yaml) {
  DeepSetup s;
  loadYamlParams(dir + "/sim.yaml", s.sim);
  s.sim.check();
  loadYamlParams(dir + "/tracker.yaml", s.tracker);
  loadYamlParams(dir + "/quantizer.yaml", s.quantizer, /*allow_unknown=*/true);
  loadYamlParams(deep_yaml, s.deep);
  s.deep.check();
  return s;
}

std::string deepSetupToYaml(DeepSetup s) {
  YAML::Node root(YAML::NodeType::Map);
  root["sim"] = configToYaml(s.sim);
  root["tracker"] = configToYaml(s.tracker);
  root["quantizer"] = configToYaml(s.quantizer);
  sonar::SomConfig som;  // no map is trained: the policy names the one the quantizer runs
  root["som"] = configToYaml(som);
  TrainConfig train;  // what evaluate and the node read: the seed and the decision structure
  train.seed = s.deep.train.seed;
  train.learn = deepDecisionConfig(s.deep.dqn);
  root["train"] = configToYaml(train);
  root["deep"] = configToYaml(s.deep);
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << root;
  return std::string("# The configuration this deep policy was trained under (written by ./yamabico train --learner deep).\n") +
         em.c_str() + "\n";
}

DeepSetup deepSetupFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(source + ": " + e.what());
  }
  if (!root.IsMap() || !root["sim"] || !root["tracker"] || !root["deep"]) {
    throw ParamError(source + ": expected the sections sim, tracker and deep");
  }
  DeepSetup s;
  readYamlParams(root["sim"], s.sim, source + " [sim]");
  s.sim.check();
  readYamlParams(root["tracker"], s.tracker, source + " [tracker]");
  if (root["quantizer"]) readYamlParams(root["quantizer"], s.quantizer, source + " [quantizer]");
  readYamlParams(root["deep"], s.deep, source + " [deep]");
  s.deep.check();
  return s;
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
