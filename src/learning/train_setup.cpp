#include "yamabico_rl/learning/train_setup.h"

#include "yamabico_rl/common/yaml_params.h"

namespace yamabico_rl {
namespace learning {

TrainSetup loadTrainSetup(const std::string& dir, const std::string& train_yaml) {
  return loadTrainSetup(ConfigSet(dir), train_yaml);
}

TrainSetup loadTrainSetup(const ConfigSet& configs, const std::string& train_yaml) {
  TrainSetup s;
  configs.load("sim.yaml", s.sim);
  s.sim.check();
  configs.load("tracker.yaml", s.tracker);
  configs.load("quantizer.yaml", s.quantizer, /*allow_unknown=*/true);
  configs.load("som.yaml", s.som);
  s.som.check();
  configs.load("train.yaml", s.train, false, train_yaml);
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
  // A record without sonar/edge_echo_range was saved before convex edges and concave corners had keys of
  // their own: its corner_echo_range then gave the box's corners (the edges) their echo as well.
  const YAML::Node sonar = root["sim"] ? root["sim"]["sonar"] : YAML::Node();
  if (sonar && sonar.IsMap() && !sonar["edge_echo_range"]) {
    s.sim.sonar.corner_echo_range = 0.0;
    s.sim.sonar.edge_echo_range = 0.0;
    if (sonar["corner_echo_range"]) {
      try {
        s.sim.sonar.edge_echo_range = sonar["corner_echo_range"].as<double>();
      } catch (const YAML::Exception&) {
        // the reader below names the bad value
      }
    }
  }
  readYamlParams(root["sim"], s.sim, source + " [sim]");
  readYamlParams(root["tracker"], s.tracker, source + " [tracker]");
  readYamlParams(root["quantizer"], s.quantizer, source + " [quantizer]");
  readYamlParams(root["som"], s.som, source + " [som]");
  readYamlParams(root["train"], s.train, source + " [train]");
  return s;
}

namespace {
PolicyWithSetup loadWithFallback(const std::string& dir, const ConfigSet* fallback, const PolicyExpectation& expect) {
  PolicyWithSetup p;
  p.loaded = loadPolicy(dir, expect);
  if (!p.loaded.config_yaml.empty()) {
    p.setup = trainSetupFromYaml(p.loaded.config_yaml, dir + "/" + kConfigFile);
    p.recorded = true;
  } else if (fallback) {
    p.setup = loadTrainSetup(*fallback);
  }
  return p;
}
}  // namespace

PolicyWithSetup loadPolicyWithSetup(const std::string& dir, const std::string& config_dir,
                                    const PolicyExpectation& expect) {
  if (config_dir.empty()) return loadWithFallback(dir, nullptr, expect);
  const ConfigSet fallback(config_dir);
  return loadWithFallback(dir, &fallback, expect);
}

PolicyWithSetup loadPolicyWithSetup(const std::string& dir, const ConfigSet& fallback, const PolicyExpectation& expect) {
  return loadWithFallback(dir, &fallback, expect);
}

}  // namespace learning
}  // namespace yamabico_rl
