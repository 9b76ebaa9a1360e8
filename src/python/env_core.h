#pragma once
/**
 * @file env_core.h
 * @brief The C++ side of the Gymnasium environment (python/yamabico_rl/gym.py): one simulated robot
 * with the perception the nodes run, stepped one control period, or one decision of the trainer's
 * decision structure, per call, so that a Python step costs one call into C++.
 *
 * The episode is the trainer's: World::reset and Perception::reset at the start (runEpisode), the wheel
 * levels of the action held for a control period (World::step), the observation rendered, tracked and
 * quantized (Perception::observe), the reward of a period decisionReward(learn, outcome, 1) and of a
 * decision of k periods decisionReward(learn, outcome, k): the sum of its periods' rewards.
 * In decision mode an action is held while decisionHolds() (the DecisionLoop's rule), so a step is
 * exactly one transition of the trainer.
 */
#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/learning/perception.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/sim/world.h"

namespace yamabico_rl {
namespace python {

/** @brief The configuration a Python object runs under: the trainer's setup and the quantizer's map. */
struct CoreSetup {
  learning::TrainSetup setup;
  sonar::KohonenMap map{sonar::GridConfig()};
  std::string source;  //!< where it was read from (messages)
};

/** @brief Number of entries of the raw observation: 7 front ranges and 5 tracker measures. */
constexpr int kRawSize = sonar::kFrontSonars + 5;

/** @brief What one env step did. */
struct EnvStep {
  double reward = 0.0;
  sim::Outcome outcome = sim::Outcome::None;
  int periods = 0;  //!< control periods the step lasted
  bool touched_wall = false, touched_obstacle = false;
};

class EnvCore {
 public:
  /** @param decisions true: a step is one decision (held while decisionHolds); false: one control period. */
  EnvCore(const CoreSetup& setup, bool decisions);

  /** @brief Starts an episode in @p scenario (throws sim::ScenarioError); reseeds the sensor noise. */
  void reset(const sim::Scenario& scenario, uint64_t noise_seed);
  /** @brief One step with action 0..8; throws std::out_of_range for another, std::logic_error when no episode runs. */
  EnvStep step(int action);

  bool running() const { return running_; }
  const learning::Observation& observation() const { return perception_.last(); }
  /** @brief The raw observation (kRawSize entries, see gym.py) into @p out. */
  void raw(float* out) const;
  /** @brief The camera image the tracker saw last (CV_8UC3, BGR). */
  const cv::Mat& image() const { return image_; }
  /** @brief A top view of the field, @p size x @p size pixels, RGB. */
  void topView(cv::Mat& out, int size) const;

  sim::World& world() { return world_; }
  const sim::World& world() const { return world_; }
  const learning::Perception& perception() const { return perception_; }
  const learning::LearnConfig& learn() const { return learn_; }
  /** @brief Control periods of the current episode. */
  int steps() const { return world_.steps(); }

 private:
  void observe();

  sim::World world_;
  learning::Perception perception_;
  learning::LearnConfig learn_;
  bool decisions_;
  bool running_ = false;
  cv::Mat image_;
  std::vector<double> ranges_;
};

/**
 * @brief Draws the field seen from above: walls, target (yellow), obstacle (blue), the robot with its
 * heading and the 7 front sonar beams to their ranges (RGB, @p size x @p size).
 */
void drawTopView(const sim::SimConfig& config, const sim::Scenario& scenario, const sim::Pose2D& robot,
                 const std::vector<sim::SonarReading>& sonars, int first_front, cv::Mat& out, int size);

}  // namespace python
}  // namespace yamabico_rl
