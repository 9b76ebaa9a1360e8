#pragma once
/**
 * @file q_table.h
 * @brief The tabular action-value function, the one-step Q-learning update of the paper (section 4.1)
 * and the greedy policy.
 *
 * An action mask (setAllowed()) takes actions out of the policy: the maximum of the update, the
 * greedy choice and learning::QController's sampling consider only the allowed actions. The values
 * of the others stay as they are (the initial value) and are saved like the rest.
 */
#include <random>
#include <vector>

#include "yamabico_rl/learning/state_space.h"

namespace yamabico_rl {
namespace learning {

class QTable {
 public:
  /** @brief states x actions values, all `initial`. */
  QTable(int states, int actions = kNumActions, double initial = 0.0);

  int states() const { return states_; }
  int actions() const { return actions_; }

  double q(int s, int a) const { return values_[index(s, a)]; }
  void set(int s, int a, double v) { values_[index(s, a)] = v; }
  /** @brief The row of state s (actions() values). */
  const double* row(int s) const { return &values_[index(s, 0)]; }
  /** @brief max over the allowed actions of Q(s, a). */
  double maxQ(int s) const;

  /** @brief Bit a set: action a may be chosen. All actions by default; refuses a mask with none. */
  void setAllowed(unsigned mask);
  unsigned allowedMask() const { return allowed_; }
  bool allowed(int a) const { return (allowed_ >> a) & 1u; }
  bool allAllowed() const { return allowed_ == allMask(); }

  /**
   * @brief Q(s,a) <- (1 - alpha) Q(s,a) + alpha (r + gamma max_a' Q(s',a')); when `terminal` the
   * episode ended in s' and its value is 0. Returns the new Q(s,a).
   */
  double update(int s, int a, double reward, int s_next, bool terminal, double alpha, double gamma);

  /**
   * @brief The greedy action argmax_a Q(s,a) over the allowed actions. Ties are broken uniformly at random with `rng` when
   * given (an unvisited state has all-equal values), else by the lowest index.
   */
  int greedy(int s, std::mt19937_64* rng = nullptr) const;

  /** @brief Number of (s, a) entries that differ from the initial value. */
  long long touched() const;
  const std::vector<double>& values() const { return values_; }
  std::vector<double>& values() { return values_; }
  bool operator==(const QTable& o) const { return states_ == o.states_ && actions_ == o.actions_ && values_ == o.values_; }

 private:
  size_t index(int s, int a) const;
  unsigned allMask() const { return actions_ >= 32 ? ~0u : (1u << actions_) - 1u; }
  int states_;
  int actions_;
  unsigned allowed_ = 0;
  double initial_;
  std::vector<double> values_;
};

}  // namespace learning
}  // namespace yamabico_rl
