#pragma once
/**
 * @file deep_policy.h
 * @brief A deep policy on disk, and the deep policy as a learning::Controller.
 *
 * A deep policy directory holds
 *   - model.ydqn          the model (deep/model_file.h): layout, network, and the configuration it was
 *                         trained under; written last, atomically: the commit point, and the one file
 *                         the loader reads;
 *   - config.yaml         a copy of that configuration, for reading (sections sim, tracker, deep);
 *   - layout.txt          the network's inputs (name, offset, scale), for reading;
 *   - summary.json        the training summary, naming the model's hash ("model");
 *   - learning_curve.csv  one row per training episode.
 * The loader rebuilds the perception from the model's configuration and refuses the model when the
 * layout that perception gives is not the model's (a model from another build of the encoder).
 */
#include <random>
#include <string>

#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/deep_setup.h"
#include "yamabico_rl/learning/deep/deep_trainer.h"
#include "yamabico_rl/learning/deep/model_file.h"
#include "yamabico_rl/learning/episode.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

struct DeepPolicy {
  DeepModel model;
  DeepSetup setup;           //!< parsed from the model's configuration
  std::string summary_json;  //!< "" when absent or naming another model
};

/** @brief Whether `dir` holds a deep policy (its model file exists). */
bool isDeepPolicyDir(const std::string& dir);

/** @brief The model of a training result under `setup`. */
DeepModel makeModel(const DeepTrainResult& r, const DeepSetup& setup);

/**
 * @brief Writes a deep policy directory (created when missing): config.yaml, layout.txt,
 * learning_curve.csv (when `curve_csv` is not empty), summary.json (with the model's hash; when
 * `summary_json`, a JSON object, is not empty), then the model, each atomically.
 */
void saveDeepPolicy(const std::string& dir, const DeepModel& model, const std::string& summary_json,
                    const std::string& curve_csv);

/** @brief Loads and checks a deep policy directory; throws ModelError (or ParamError for its configuration). */
DeepPolicy loadDeepPolicy(const std::string& dir);

/**
 * @brief The deep policy behind learning::Controller (one decision per control period: run it with
 * LearnConfig::repeat_until_change false): encodes each Observation (detection, vision state, ranges)
 * with its own history, and acts greedily. Observations carry no camera image: a model that needs one
 * is refused at construction.
 */
class DeepController : public Controller {
 public:
  DeepController(const DeepModel& model, const DeepSetup& setup);
  void reset() override;
  int act(const Observation& obs, std::mt19937_64& rng) override;
  const ObservationEncoder& encoder() const { return encoder_; }

 private:
  ObservationEncoder encoder_;
  QFunction q_;
  unsigned mask_;
  int first_sonar_;
  int last_action_ = -1;
  std::vector<float> x_;
};

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
