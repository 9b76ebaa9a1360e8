#pragma once
/**
 * @file episode_log.h
 * @brief The record of a learning run, kept in one place for the trainer, the train tool and the q_policy
 * node: the moving success window and the stop rule (paper section 5.1: learning ends when the success
 * rate exceeds 95 %), the best window seen, the outcome counts, and the rows of learning_curve.csv.
 *
 * Only episodes that count go into the window: full-task trials (not the trainer's easy missions) that ended
 * by themselves (success, collision or timeout; an episode ended by a reset does not count). Every episode
 * gets a row in the curve.
 */
#include <deque>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace learning {

/** @brief One row of learning_curve.csv. */
struct CurvePoint {
  long long episode = 0;
  bool full_task = false;
  double start_distance = 0.0;  //!< [m] robot centre to target centre at the start
  int outcome = 0;              //!< sim::Outcome
  int steps = 0;                //!< control periods
  long long decisions = 0;
  double temperature = 0.0;     //!< the exploration of the episode (Boltzmann temperature; epsilon)
  double window_success = 0.0;  //!< success rate over the window, this episode included
  double wall_s = 0.0;          //!< [s] since the run started
};

/** @brief The header line of learning_curve.csv (without the newline). */
extern const char* const kCurveHeader;

class EpisodeLog {
 public:
  /**
   * @param window          episodes in the moving success window
   * @param target_success  the stop rule: a full window's success rate above this (>= 1: never)
   * @param max_episodes    done after this many episodes (0: never)
   */
  EpisodeLog(int window = 100, double target_success = 1.0, long long max_episodes = 0);

  /**
   * @brief Records a finished episode; @p p.window_success is filled in. Returns the row as recorded.
   * @param counts the episode counts for the window and the stop rule (see the file comment)
   */
  const CurvePoint& add(CurvePoint p, bool counts);

  /** @brief Success rate over the window so far (0 when empty). */
  double windowSuccess() const;
  int windowSize() const { return static_cast<int>(window_.size()); }
  int window() const { return window_size_; }
  /** @brief The stop rule: the window is full and its success rate exceeds the target. */
  bool reached() const { return reached_; }
  /** @brief reached(), or max_episodes recorded. */
  bool done() const;

  long long episodes() const { return static_cast<long long>(curve_.size()); }
  long long counted() const { return counted_; }
  long long successes() const { return successes_; }
  long long collisions() const { return collisions_; }
  long long timeouts() const { return timeouts_; }
  long long resets() const { return resets_; }
  /** @brief Best success rate of a full window, the episode that ended it and its wall time (-1: none yet). */
  double bestSuccess() const { return best_; }
  long long bestEpisode() const { return best_episode_; }
  double bestWall() const { return best_wall_; }

  const std::vector<CurvePoint>& curve() const { return curve_; }
  /** @brief learning_curve.csv: the header and every row. */
  std::string curveCsv() const;
  /**
   * @brief The log's figures for a summary.json: episodes, full_task_episodes, successes, collisions,
   * timeouts, resets, success_rate (the window's), window, best_success_rate, best_episode, best_wall_s,
   * reached_target.
   */
  nlohmann::json summary() const;

 private:
  int window_size_;
  double target_;
  long long max_episodes_;
  std::deque<bool> window_;
  int window_successes_ = 0;
  bool reached_ = false;
  long long counted_ = 0, successes_ = 0, collisions_ = 0, timeouts_ = 0, resets_ = 0;
  double best_ = 0.0;
  long long best_episode_ = -1;
  double best_wall_ = 0.0;
  std::vector<CurvePoint> curve_;
};

}  // namespace learning
}  // namespace yamabico_rl
