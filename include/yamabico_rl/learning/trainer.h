#pragma once
/**
 * @file trainer.h
 * @brief The paper's whole procedure in one process, on the core objects the nodes run:
 * exploration -> Kohonen map -> Q-learning over random scenarios, until the success rate over a
 * moving window of full-task trials exceeds the target (95 %), or a limit.
 *
 * Learning from Easy Missions (Asada et al.): episodes start near the target, facing it; when the
 * success rate over the last lem_window episodes of a level exceeds lem_advance_rate, the start moves
 * lem_distance_step farther and the heading spread widens, until the level reaches the full task
 * (the random scenario generator: any start, any heading). Only full-task episodes count for the stop
 * rule and for the reported success rate.
 *
 * Batches and workers: with a batch of 1 episode every decision updates the table at once (exactly
 * what the policy node does in learn mode), through a QLearner (episode.h), which also keeps the
 * per-state decision counts of the "visits" temperature schedule and, when replay_episodes > 0,
 * replays past episodes after each one. With a batch of B > 1, B episodes run on a frozen table and
 * frozen counts, shared out among `workers` threads as each becomes free; their transitions are
 * applied afterwards in episode order (each episode's replay after its own updates). Every episode's
 * scenario and action sampling (and, in a batch, its sensor noise) come from random streams seeded by
 * (seed, episode index), so the table
 * depends on the seed and B only, not on the number of threads or their timing. The wall-time limit is
 * the one thing that can: for a reproducible run stop it by max_episodes (or the target).
 *
 * The curve's temperature is the schedule's temperature of the episode ("episodes") or the mean over
 * the episode's decisions of the states' temperatures ("visits").
 */
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/learning/episode_log.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sonar/som_config.h"
#include "yamabico_rl/sonar/sonar_state.h"
#include "yamabico_rl/vision/tracker_config.h"

namespace yamabico_rl {
namespace learning {

struct TrainConfig {
  int seed = 1;                       //!< seeds everything of a run
  int workers = 1;                    //!< threads that run a batch's episodes (see the file comment)
  int batch = 0;                      //!< episodes per batch on a frozen table; 0: as many as workers
  long long exploration_steps = 60000;//!< random-exploration control periods for the Kohonen map
  long long max_episodes = 24000;     //!< stop here at the latest
  double max_seconds = 600.0;         //!< [s] stop here at the latest (wall time)
  int window = 100;                   //!< full-task trials in the moving success window
  double target_success = 0.95;       //!< stop when the window's success rate exceeds this
  bool lem = false;                   //!< Learning from Easy Missions
  double lem_start_distance = 0.55;   //!< [m] centre-to-centre start distance of the first level
  double lem_distance_step = 0.25;    //!< [m] added per level
  double lem_advance_rate = 0.8;      //!< success rate over lem_window that advances a level
  int lem_window = 40;                //!< episodes per level window
  double lem_start_heading_deg = 20;  //!< [deg] heading spread at the first level (grows to 180 at the full task)
  double progress_interval = 1.0;     //!< [s] between progress lines on stderr
  LearnConfig learn;

  /** Episodes per batch: `batch`, or `workers` when it is 0. */
  int batchSize() const { return batch > 0 ? batch : workers; }

  template <class V>
  void visit(V& v) {
    v("seed", seed, 0, 2147483647, "random seed of the run");
    v("workers", workers, 1, 64, "threads running a batch's episodes");
    v("batch", batch, 0, 4096, "episodes per batch on a frozen table (0: workers)");
    v("exploration_steps", exploration_steps, 100, 1e9, "exploration control periods for the SOM");
    v("max_episodes", max_episodes, 1, 1e12, "episode limit");
    v("max_seconds", max_seconds, 0.1, 1e7, "[s] wall-time limit");
    v("window", window, 1, 1000000, "full-task trials in the success window");
    v("target_success", target_success, 0.0, 1.0, "stop above this success rate");
    v("lem/enabled", lem, 0, 1, "learning from easy missions");
    v("lem/start_distance", lem_start_distance, 0.0, 100.0, "[m] first level's start distance");
    v("lem/distance_step", lem_distance_step, 0.01, 100.0, "[m] distance added per level");
    v("lem/advance_rate", lem_advance_rate, 0.0, 1.0, "success rate that advances a level");
    v("lem/window", lem_window, 1, 1000000, "episodes per level window");
    v("lem/start_heading_deg", lem_start_heading_deg, 0.0, 180.0, "[deg] first level's heading spread");
    v("progress_interval", progress_interval, 0.0, 1e6, "[s] between progress lines");
    PrefixedVisitor<V> lv(v, "learning/");
    learn.visit(lv);
  }
};

/** @brief Everything the trainer runs on: the simulator, the perception and the learning configs. */
struct TrainSetup {
  sim::SimConfig sim;
  vision::TrackerConfig tracker;
  sonar::QuantizerConfig quantizer;
  sonar::SomConfig som;
  TrainConfig train;
};

struct TrainSummary {
  long long episodes = 0;
  long long full_task_episodes = 0;
  long long steps = 0;           //!< control periods of Q-learning (exploration excluded)
  long long exploration_steps = 0;
  double wall_s = 0.0;           //!< whole run
  double exploration_s = 0.0, som_s = 0.0, learning_s = 0.0;
  double success_rate = 0.0;     //!< over the last window of full-task trials
  double best_success_rate = 0.0;//!< best success rate over a full window of full-task trials during the run
  long long best_episode = -1;   //!< episode (0-based) that ended that best window
  double best_wall_s = 0.0;      //!< [s] learning time when it ended
  bool reached = false;          //!< the target success rate was exceeded
  double som_quantization_error = 0.0, som_topographic_error = 0.0;
  double steps_per_s = 0.0;      //!< learning control periods per second
};

/** @brief The result of a run: the map, the policy learned with it, the episode log and the summary. */
struct TrainResult {
  sonar::KohonenMap map;
  std::unique_ptr<Policy> policy;
  EpisodeLog log;
  TrainSummary summary;
};

/** @brief Random exploration for the map: far-zone front readings (normalised rows). */
sonar::SampleMatrix exploreFarZone(const sim::SimConfig& sim, const sonar::QuantizerConfig& quantizer,
                                   const sonar::KohonenMap& shape, long long steps, uint64_t seed, long long* near = nullptr);

/**
 * @brief Runs the whole procedure. `progress`, when given, receives a progress line about every
 * progress_interval seconds; `stop` is polled between episodes (a signal handler can set it).
 */
TrainResult train(const TrainSetup& setup, const std::function<void(const std::string&)>& progress = {},
                  const volatile bool* stop = nullptr);

/**
 * @brief Learning alone: `policy` (configured here with setup.train.learn) learns over episodes run on copies
 * of `prototype` (the perception, with its map), recorded in `log`, until the stop rule or a limit.
 */
void learn(const TrainSetup& setup, const Perception& prototype, Policy& policy, EpisodeLog& log,
           TrainSummary& summary, const std::function<void(const std::string&)>& progress = {},
           const volatile bool* stop = nullptr);

/** @brief The same for a Q table on a given map, starting from `q` (all zero for a fresh run); rows appended to `curve`. */
void learn(const TrainSetup& setup, const sonar::KohonenMap& map, QTable& q, std::vector<CurvePoint>& curve,
           TrainSummary& summary, const std::function<void(const std::string&)>& progress = {},
           const volatile bool* stop = nullptr);

}  // namespace learning
}  // namespace yamabico_rl
