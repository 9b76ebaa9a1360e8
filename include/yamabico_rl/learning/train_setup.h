#pragma once
/**
 * @file train_setup.h
 * @brief Reading the trainer's configuration from the package's config files, and writing it back
 * as the config.yaml of a policy (sections sim, tracker, quantizer, som, train).
 */
#include <string>

#include "yamabico_rl/common/config_profile.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/trainer.h"

namespace yamabico_rl {
namespace learning {

/**
 * @brief sim.yaml, tracker.yaml, quantizer.yaml (its node-only keys are skipped) and som.yaml from
 * `config_dir`, and the trainer's own parameters from `train_yaml`; all checked.
 */
TrainSetup loadTrainSetup(const std::string& config_dir, const std::string& train_yaml);

/**
 * @brief The same from a config set: each file with the overlays of its profiles (config_profile.h); the
 * trainer's parameters from @p train_yaml (empty: the set's train.yaml), then the profiles' train.yaml.
 */
TrainSetup loadTrainSetup(const ConfigSet& configs, const std::string& train_yaml = "");

/** @brief The whole setup as YAML text, one section per config. */
std::string trainSetupToYaml(TrainSetup setup);

/** @brief Reads back the text trainSetupToYaml() wrote (a policy's config.yaml); throws ParamError. */
TrainSetup trainSetupFromYaml(const std::string& text, const std::string& source);

/** @brief A policy with the configuration it runs under. */
struct PolicyWithSetup {
  LoadedPolicy loaded;
  TrainSetup setup;       //!< the policy's recorded config.yaml, else the fallback
  bool recorded = false;  //!< setup is the policy's own record
};

/**
 * @brief Loads the policy in @p dir and the configuration it was trained under: its config.yaml when it
 * recorded one, else the package's files in @p config_dir (loadTrainSetup(config_dir, config_dir/train.yaml)),
 * or the built-in defaults when @p config_dir is empty. Throws PolicyError or ParamError.
 */
PolicyWithSetup loadPolicyWithSetup(const std::string& dir, const std::string& config_dir,
                                    const PolicyExpectation& expect = {});
/** @brief The same with the config set @p fallback (its files and profiles) for a policy without a record. */
PolicyWithSetup loadPolicyWithSetup(const std::string& dir, const ConfigSet& fallback,
                                    const PolicyExpectation& expect = {});

}  // namespace learning
}  // namespace yamabico_rl
