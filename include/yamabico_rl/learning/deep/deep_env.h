#pragma once
/**
 * @file deep_env.h
 * @brief One simulated robot as the deep learner sees it: the world, the perception the node graph
 * runs (camera rendered, yellow blob tracked, vision state with its lost side, sonars read), the
 * observation encoder, and a decision of `action_repeat` control periods.
 *
 * Reward as in the paper: 1 when the decision reaches the target, 0 otherwise; a collision ends the
 * episode in a terminal state, a timeout (the simulator's max_steps) too with timeout_terminal, else
 * it is cut short (the learner bootstraps from where it stopped).
 */
#include <opencv2/core.hpp>

#include <memory>
#include <random>
#include <vector>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/learning/deep/observation_encoder.h"
#include "yamabico_rl/learning/deep/q_function.h"
#include "yamabico_rl/learning/deep/replay.h"
#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief Camera, tracker, vision state and sonar ranges of a world, encoded. */
class DeepPerception {
 public:
  DeepPerception(const sim::SimConfig& sim, const vision::TrackerConfig& tracker, const ObservationConfig& obs,
                 int decision_limit);
  const ObservationEncoder& encoder() const { return encoder_; }
  const ObservationLayout& layout() const { return encoder_.layout(); }
  /** @brief Start of an episode. */
  void reset();
  /** @brief Reads `world` now (image, tracker, ranges) and writes the encoded observation. */
  void observe(sim::World& world, int last_action, float* out);
  /** @brief The same from an image and the sonar ranges (the ROS path's inputs). */
  void observe(const cv::Mat& bgr, const std::vector<double>& ranges, int last_action, float* out);
  const vision::Detection& detection() const { return detection_; }
  int visionState() const { return vision_state_id_; }

 private:
  vision::BlobTracker tracker_;
  vision::VisionState vision_state_;
  ObservationEncoder encoder_;
  int first_sonar_ = 0;
  cv::Mat image_;
  std::vector<double> ranges_;
  vision::Detection detection_;
  int vision_state_id_ = 0;
};

/** @brief Decisions per episode: ceil(max_steps / action_repeat). */
int decisionLimit(const sim::SimConfig& sim, const DqnConfig& dqn);
/** @brief Index of the first of the 7 front sonars in the ring (the one at -90 deg). */
int firstFrontSonar(const sim::SimConfig& sim);

/** @brief What one decision did. */
struct DecisionResult {
  float reward = 0.0f;
  StepEnd end = StepEnd::None;
  sim::Outcome outcome = sim::Outcome::None;  //!< None while the episode goes on
  int periods = 0;
};

class DeepEnv {
 public:
  DeepEnv(const sim::SimConfig& sim, const vision::TrackerConfig& tracker, const DeepConfig& deep);
  /** @brief Starts an episode; obs() is its first observation. */
  void begin(const sim::Scenario& s);
  /** @brief Holds `action` for action_repeat control periods (or until the episode ends). */
  DecisionResult step(int action);
  const std::vector<float>& obs() const { return obs_; }
  int dim() const { return static_cast<int>(obs_.size()); }
  sim::World& world() { return world_; }
  DeepPerception& perception() { return perception_; }
  /** @brief The episode so far (outcome, steps, decisions, path, collision kind). */
  const EpisodeResult& result() const { return result_; }

 private:
  sim::World world_;
  DeepPerception perception_;
  DqnConfig dqn_;
  std::vector<float> obs_;
  int last_action_ = -1;
  EpisodeResult result_;
  sim::Pose2D last_pose_;
};

/**
 * @brief Runs one episode greedily (or epsilon-greedily with `epsilon` > 0 and `rng`) with `q` and
 * the allowed actions `mask`; returns its result.
 */
EpisodeResult runGreedyEpisode(DeepEnv& env, QFunction& q, unsigned mask, const sim::Scenario& s,
                               double epsilon = 0.0, std::mt19937_64* rng = nullptr);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
