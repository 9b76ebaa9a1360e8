#pragma once
/**
 * @file deep_setup.h
 * @brief What the deep learner runs on (the simulator, the tracker, the quantizer the node graph runs beside
 * it, the learner's own config), read from the package's config files and written into a deep policy as its
 * configuration: the sections of the table's config.yaml (sim, tracker, quantizer, som, train, whose
 * learning section is the deep policy's decision structure, deepDecisionConfig()) and deep.
 */
#include <string>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/vision/tracker_config.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief Everything the deep learner runs on. */
struct DeepSetup {
  sim::SimConfig sim;
  vision::TrackerConfig tracker;
  sonar::QuantizerConfig quantizer;  //!< the sonar_quantizer's (its first_sonar, D_T), as in the table's record
  DeepConfig deep;
};

/** @brief sim.yaml, tracker.yaml and quantizer.yaml of `config_dir`, and the learner's deep.yaml; all checked. */
DeepSetup loadDeepSetup(const std::string& config_dir, const std::string& deep_yaml);
/** @brief The setup as YAML (sections sim, tracker, quantizer, som, train, deep): a deep policy's config.yaml. */
std::string deepSetupToYaml(DeepSetup s);
/** @brief Reads back deepSetupToYaml's text (sections sim, tracker, deep; quantizer when there); throws ParamError. */
DeepSetup deepSetupFromYaml(const std::string& text, const std::string& source);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
