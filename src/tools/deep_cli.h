#pragma once
// The deep learner's command line (train --learner deep, bench deep): --set KEY=VALUE overrides of
// config/deep.yaml, and the setup they run on (sim.yaml, tracker.yaml, quantizer.yaml of --config-dir, the
// learner's --config).
#include <cstring>
#include <string>
#include <vector>

#include "cli.h"
#include "yamabico_rl/learning/deep/deep_setup.h"

namespace yamabico_rl {
namespace cli {

/** @brief Takes the (repeatable) "--set KEY=VALUE" pairs out of argv; the rest is returned for Args. */
inline std::vector<char*> takeSets(int argc, char** argv, std::vector<std::string>& sets) {
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  return rest;
}

/**
 * @brief The deep setup from --config-dir and --profile (sim.yaml, tracker.yaml, quantizer.yaml with the profiles'
 * overlays: cli::configSet) and --config (deep.yaml) with the overrides.
 */
inline learning::deep::DeepSetup loadDeepSetup(const Args& args, const std::vector<std::string>& sets) {
  const ConfigSet configs = configSet(args);
  const std::string deep_yaml = args.str("config", configs.path("deep.yaml"));
  YAML::Node root;
  try {
    root = YAML::LoadFile(deep_yaml);
  } catch (const YAML::Exception& e) {
    throw ParamError("cannot read config '" + deep_yaml + "': " + e.what());
  }
  if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--set expects KEY=VALUE, got '" + s + "'");
    const std::vector<std::string> parts = splitParamName(s.substr(0, eq));
    YAML::Node node;
    node.reset(root);
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = node[parts[i]];
      node.reset(child);
    }
    node[parts.back()] = YAML::Load(s.substr(eq + 1));
  }
  learning::deep::DeepSetup setup;
  configs.load("sim.yaml", setup.sim);
  setup.sim.check();
  configs.load("tracker.yaml", setup.tracker);
  configs.load("quantizer.yaml", setup.quantizer, /*allow_unknown=*/true);
  readYamlParams(root, setup.deep, deep_yaml + (sets.empty() ? "" : " with --set"));
  setup.deep.check();
  return setup;
}

}  // namespace cli
}  // namespace yamabico_rl
