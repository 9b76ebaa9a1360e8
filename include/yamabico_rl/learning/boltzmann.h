#pragma once
/**
 * @file boltzmann.h
 * @brief Boltzmann (softmax) action selection over Q values, numerically stable and seeded, and the
 * temperature schedule.
 *
 * p(a) = exp((Q(s,a) - max_b Q(s,b)) / T) / sum_c exp((Q(s,c) - max_b Q(s,b)) / T). Subtracting the
 * maximum keeps every exponent <= 0, so no overflow at any temperature; T -> 0 tends to greedy.
 *
 * Schedule "episodes": T(e) = max(t_min, t_start * t_decay^e) after e episodes, the same in every state.
 * Schedule "visits" (the default): each state has its own temperature, T(n) = max(t_min,
 * t_start * t_decay^n) after n decisions were taken in that state (a GLIE schedule: a state is explored
 * while it is new and becomes greedy as it is learned, whatever the curriculum level or the episode
 * count); the learner keeps the per-state decision counts (QController::setVisits).
 * With `spread_scaled` the effective temperature in a state is T * (max Q(s) - min Q(s)) + t_floor, so
 * that the amount of exploration follows how much the values of that state differ (a state whose
 * actions are all worth the same is explored uniformly whatever their scale).
 */
#include <random>
#include <string>

namespace yamabico_rl {
namespace learning {

struct BoltzmannConfig {
  double t_start = 0.1;        //!< temperature of a new state (visits) or at episode 0 (episodes)
  double t_decay = 0.99;       //!< multiplied in per decision taken in the state (visits) or per episode (episodes)
  double t_min = 0.005;        //!< lower bound of the schedule
  bool spread_scaled = false;  //!< scale T by the spread of the state's Q values
  double t_floor = 1e-4;       //!< added to the scaled temperature (spread_scaled only)
  std::string schedule = "visits";  //!< "visits" (per state) or "episodes" (per episode, all states)

  template <class V>
  void visit(V& v) {
    v("boltzmann/t_start", t_start, 1e-9, 1e9, "temperature at episode 0");
    v("boltzmann/t_decay", t_decay, 0.0, 1.0, "per-episode decay factor");
    v("boltzmann/t_min", t_min, 1e-9, 1e9, "lowest temperature");
    v("boltzmann/spread_scaled", spread_scaled, 0, 1, "scale the temperature by the spread of Q(s)");
    v("boltzmann/t_floor", t_floor, 0.0, 1e9, "added to the spread-scaled temperature");
    v("boltzmann/schedule", schedule, 0, 0, "episodes (one temperature per episode) or visits (per state, from its decision count)");
  }
  /** @brief True for the "visits" schedule. */
  bool perState() const { return schedule == "visits"; }
  /** @brief Refuses an unknown schedule name (yamabico_rl::ParamError). */
  void check() const;
};

/**
 * @brief T(e) of the schedule: max(t_min, t_start * t_decay^e). With the "episodes" schedule e counts
 * episodes; with "visits" it is the number of decisions taken in the state.
 */
double scheduledTemperature(const BoltzmannConfig& c, long long episodes);
/** @brief The temperature used in a state whose values are q[0..n-1] (spread scaling applied). */
double effectiveTemperature(const BoltzmannConfig& c, double scheduled, const double* q, int n);

/** @brief Softmax probabilities of q[0..n-1] at temperature t > 0 into p[0..n-1]. */
void boltzmannProbabilities(const double* q, int n, double t, double* p);

/** @brief Draws an action from the softmax of q[0..n-1] at temperature t > 0. */
int boltzmannSample(const double* q, int n, double t, std::mt19937_64& rng);

}  // namespace learning
}  // namespace yamabico_rl
