#pragma once
/**
 * @file deep_trainer.h
 * @brief Training the deep Q-learner from scratch on random scenarios, with `envs` simulated robots
 * feeding one learner.
 *
 * Rounds: in round k every environment takes round_decisions decisions with the network as it was
 * at the end of round k-1 (epsilon-greedy or Boltzmann, the schedule read at the round's start),
 * while the learner takes its gradient steps on the replay memory as it was at the end of round k-1;
 * then the round's decisions enter the memory, environment by environment, and the new weights go
 * to the collectors. The collectors run on `threads` threads beside the learner's (0: one after the
 * other on one), and nothing depends on the threads or their timing: the result is a function of the
 * seed, the configuration and `envs` alone (the wall-time limit aside: stop by max_decisions for a
 * reproducible run).
 *
 * The run ends at the first round boundary at or after max_decisions (or at the wall-time limit).
 * Gradient steps: after learning_starts decisions, one per train_every decisions collected.
 * Checks (check_every > 0): from check_from decisions on, every check_every decisions, the network the
 * collectors hold is run greedily on check_episodes scenarios of their own stream (seed, i, 21; the
 * same ones each time), on the collectors' threads after their round; after the run the last network
 * is checked too, and the result is the network with the best check (the earliest among equals).
 * Every episode's scenario, action sampling and sensor noise come from random streams seeded by
 * (seed, episode), episode = k * envs + e for environment e's k-th episode; the replay's sampling
 * and the network's initialisation from the seed.
 */
#include <functional>
#include <string>
#include <vector>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/learning/deep/deep_setup.h"
#include "yamabico_rl/learning/deep/observation_encoder.h"
#include "yamabico_rl/learning/deep/q_function.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief One finished training episode (a row of learning_curve.csv). */
struct DeepCurvePoint {
  long long episode = 0;
  double start_distance = 0.0;  //!< [m] robot to target at the start
  int outcome = 0;              //!< sim::Outcome
  int steps = 0;                //!< control periods
  int decisions = 0;
  double epsilon = 0.0;         //!< exploration (epsilon or temperature) of its round
  double window_success = 0.0;  //!< success rate over the last `window` episodes
  double wall_s = 0.0;
  long long total_decisions = 0;//!< decisions of the run when it ended
  double loss = 0.0;            //!< mean loss of the last round's gradient steps
};

struct DeepTrainSummary {
  long long episodes = 0;
  long long decisions = 0;
  long long steps = 0;            //!< control periods
  long long updates = 0;          //!< gradient steps
  long long rounds = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;             //!< process CPU time (both cores)
  double collect_s = 0.0;         //!< [s] summed time of the collectors' phases (CPU of their threads)
  double learn_s = 0.0;           //!< [s] CPU time of the learner's gradient steps
  double steps_per_s = 0.0;       //!< control periods per wall second
  double updates_per_s = 0.0;
  double success_rate = 0.0;      //!< over the last window of episodes
  double best_success_rate = 0.0; //!< best full window during the run
  double last_loss = 0.0;
  double final_epsilon = 0.0;
  bool stopped_by_time = false;
  double load_average = 0.0;      //!< 1-minute load average at the end (the machine's other work)
  std::vector<std::pair<long long, double>> checks;  //!< (decisions, greedy success) of each check
  long long kept_decisions = -1;  //!< decisions when the kept network was handed out (-1: the last one)
  double kept_check = -1.0;       //!< its check's success rate (-1: no checks)
};

struct DeepTrainResult {
  ObservationLayout layout;
  MlpParams net;
  std::vector<DeepCurvePoint> curve;
  DeepTrainSummary summary;
};

/**
 * @brief Trains from scratch (or from `init`'s weights). `progress` receives a line about every
 * progress_interval seconds; `stop` is polled between rounds.
 */
DeepTrainResult trainDeep(const DeepSetup& setup, const std::function<void(const std::string&)>& progress = {},
                          const volatile bool* stop = nullptr, const MlpParams* init = nullptr);

/** @brief The exploration (epsilon or temperature) after `decisions` decisions. */
double explorationAt(const DqnConfig& c, long long decisions);

/** @brief learning_curve.csv: the table trainer's columns (temperature = the exploration), then the deep ones. */
std::string curveCsv(const std::vector<DeepCurvePoint>& curve);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
