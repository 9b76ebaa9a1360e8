#pragma once
/**
 * @file deep_policy.h
 * @brief The deep Q-learner's policy: a network over the robot's own readings as a learning::Policy of
 * kind "deep", its controller, and its commit file deep_policy.txt.
 *
 * A deep policy directory is a policy directory (policy.h) whose commit file is deep_policy.txt:
 * @code
 *   yamabico_deep_policy 1
 *   map som_0123456789abcdef.map      (the Kohonen map the sonar_quantizer runs beside it)
 *   model model_0123456789abcdef.ydqn (the network, its input layout and configuration: model_file.h)
 *   config 0123456789abcdef           (contentHash of config.yaml, the model's own configuration)
 * @endcode
 * The model is named by its content; config.yaml is the configuration the model carries (sections sim,
 * tracker, quantizer, som, train as the table's, so that evaluate and the node read the simulator and the
 * decision structure from it; and deep, the learner's own). Loading checks the commit file, the model's
 * checksum and layout against the perception its configuration gives, the map's and the config's hashes;
 * anything else is a PolicyError (ModelError) naming the file and the fault, never a half-loaded policy.
 *
 * The network decides every control period (the decision structure has repeat_until_change false) from the
 * observation encoder's view of Observation (detection, vision state, the 7 front ranges) with its own frame
 * history; it does not learn online (learnsOnline() is false: it is trained by `./yamabico train --learner
 * deep`, learning/deep/deep_trainer.h).
 */
#include <memory>
#include <random>
#include <string>

#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/deep_setup.h"
#include "yamabico_rl/learning/deep/deep_trainer.h"
#include "yamabico_rl/learning/deep/model_file.h"
#include "yamabico_rl/learning/policy.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

constexpr const char* kDeepKind = "deep";
constexpr const char* kDeepFile = "deep_policy.txt";
constexpr int kDeepPolicyVersion = 1;

/** @brief The name a model is saved under: model_<contentHash of its bytes>.ydqn. */
std::string modelFileName(const std::string& model_bytes);

/**
 * @brief The greedy (or Boltzmann, temperature > 0) controller of a deep network: encodes each Observation
 * with its own history and acts on the network's values. One per episode and thread.
 */
class DeepController : public Controller {
 public:
  DeepController(const DeepModel& model, const DeepSetup& setup, double temperature = 0.0);
  void reset() override;
  int act(const Observation& obs, std::mt19937_64& rng) override;
  double exploration() const override { return temperature_; }
  const ObservationEncoder& encoder() const { return encoder_; }
  /** @brief The action values of the last act() (9 floats; NaN before the first). */
  const float* values() const { return values_; }
  bool lastValues(double* values) const override;

 private:
  ObservationEncoder encoder_;
  QFunction q_;
  unsigned mask_;
  double temperature_;
  int last_action_ = -1;
  std::vector<float> x_;
  float values_[9];
};

/** @brief The network and the map, as a policy (see the file comment). */
class DeepPolicy : public Policy {
 public:
  /** @throws ModelError when the model does not fit the perception its configuration gives, ParamError for that configuration */
  DeepPolicy(DeepModel model, sonar::KohonenMap map);

  std::string kind() const override { return kDeepKind; }
  /**
   * @brief Refuses (std::invalid_argument) a decision structure that holds actions (the network decides every
   * period), and a model the decision loop cannot run (one that looks at the camera image, or decides every
   * k > 1 periods: the trainer runs those).
   */
  void configure(const LearnConfig& learn) override;
  void checkFits(const StateSpace& space) const override;
  /** @brief Greedy or Boltzmann at mode.temperature; mode.explore is refused (no online learning). */
  std::unique_ptr<Controller> controller(const ActingMode& mode) const override;
  bool learnsOnline() const override { return false; }
  void learn(const Transition& tr) override;
  void endEpisode(const std::vector<Transition>& episode) override;
  void retractLast() override {}
  /**
   * @brief The network's values for @p obs seen alone (its history filled with this frame, as at an episode's
   * start): what the network makes of one reading, for `policy values` and analyze.
   */
  void actionValues(const Observation& obs, double* values) const override;
  unsigned actionMask() const override { return setup_.deep.dqn.actionMask(); }
  const sonar::KohonenMap& map() const override { return map_; }
  /** @brief @p config_yaml must be empty or the model's own configuration (the model carries it). */
  void save(const std::string& dir, const std::string& config_yaml, const std::string& summary_json) const override;
  std::string describe() const override;

  const DeepModel& model() const { return model_; }
  const DeepSetup& setup() const { return setup_; }

 private:
  DeepModel model_;
  DeepSetup setup_;
  sonar::KohonenMap map_;
};

/** @brief The decision structure of a deep policy (repeat_until_change false, its discount, mask, timeouts). */
LearnConfig deepDecisionConfig(const DqnConfig& dqn);

/** @brief The model of a training result under `setup`. */
DeepModel makeModel(const DeepTrainResult& r, const DeepSetup& setup);

/** @brief Loads and checks a deep policy directory; throws PolicyError (ModelError). */
LoadedPolicy loadDeepPolicy(const std::string& dir, const PolicyExpectation& expect = {});

/** @brief The deep kind for registerPolicyKind() (always registered, as the table's). */
PolicyKind deepPolicyKind();

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
