#include "yamabico_rl/learning/q_table.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace yamabico_rl {
namespace learning {

QTable::QTable(int states, int actions, double initial)
    : states_(states), actions_(actions), initial_(initial) {
  if (states < 1 || actions < 1) throw std::invalid_argument("a Q table needs at least one state and one action");
  values_.assign(static_cast<size_t>(states) * static_cast<size_t>(actions), initial);
  allowed_ = allMask();
}

void QTable::setAllowed(unsigned mask) {
  mask &= allMask();
  if (mask == 0) throw std::invalid_argument("an action mask must allow at least one action");
  allowed_ = mask;
}

size_t QTable::index(int s, int a) const {
  if (s < 0 || s >= states_ || a < 0 || a >= actions_) {
    throw std::out_of_range("Q(" + std::to_string(s) + ", " + std::to_string(a) + ") is outside the table");
  }
  return static_cast<size_t>(s) * static_cast<size_t>(actions_) + static_cast<size_t>(a);
}

double QTable::maxQ(int s) const {
  const double* r = row(s);
  if (allAllowed()) return *std::max_element(r, r + actions_);
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < actions_; ++a) {
    if (allowed(a)) best = std::max(best, r[a]);
  }
  return best;
}

double QTable::update(int s, int a, double reward, int s_next, bool terminal, double alpha, double gamma) {
  double& q = values_[index(s, a)];
  const double target = reward + (terminal ? 0.0 : gamma * maxQ(s_next));
  q = (1.0 - alpha) * q + alpha * target;
  return q;
}

int QTable::greedy(int s, std::mt19937_64* rng) const {
  const double* r = row(s);
  const double best = maxQ(s);
  int ties = 0;
  for (int a = 0; a < actions_; ++a) {
    if (allowed(a) && r[a] == best) {
      if (!rng) return a;
      ++ties;
    }
  }
  int pick = std::uniform_int_distribution<int>(0, ties - 1)(*rng);
  for (int a = 0; a < actions_; ++a) {
    if (allowed(a) && r[a] == best && pick-- == 0) return a;
  }
  return 0;  // unreachable
}

long long QTable::touched() const {
  long long n = 0;
  for (double v : values_) n += v != initial_;
  return n;
}

}  // namespace learning
}  // namespace yamabico_rl
