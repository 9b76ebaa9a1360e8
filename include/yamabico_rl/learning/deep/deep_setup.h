#pragma once
/**
 * @file deep_setup.h
 * @brief What the deep learner runs on (the simulator, the tracker, the learner's own config), read
 * from the package's config files and written into a deep policy as its configuration.
 */
#include <string>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/vision/tracker_config.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief Everything the deep learner runs on. */
struct DeepSetup {
  sim::SimConfig sim;
  vision::TrackerConfig tracker;
  DeepConfig deep;
};

/** @brief sim.yaml and tracker.yaml of `config_dir`, and the learner's deep.yaml; all checked. */
DeepSetup loadDeepSetup(const std::string& config_dir, const std::string& deep_yaml);
/** @brief The setup as YAML (sections sim, tracker, deep): a deep policy's config.yaml. */
std::string deepSetupToYaml(DeepSetup s);
/** @brief Reads back deepSetupToYaml's text; throws ParamError. */
DeepSetup deepSetupFromYaml(const std::string& text, const std::string& source);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
