#include "yamabico_rl/learning/boltzmann.h"

#include <algorithm>
#include <cmath>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace learning {

void BoltzmannConfig::check() const {
  if (schedule != "episodes" && schedule != "visits") {
    throw ParamError("parameter 'boltzmann/schedule' = '" + schedule + "' is neither 'episodes' nor 'visits'");
  }
}

double scheduledTemperature(const BoltzmannConfig& c, long long episodes) {
  return std::max(c.t_min, c.t_start * std::pow(c.t_decay, static_cast<double>(episodes)));
}

double effectiveTemperature(const BoltzmannConfig& c, double scheduled, const double* q, int n) {
  if (!c.spread_scaled) return scheduled;
  const auto mm = std::minmax_element(q, q + n);
  return scheduled * (*mm.second - *mm.first) + c.t_floor;
}

void boltzmannProbabilities(const double* q, int n, double t, double* p) {
  const double best = *std::max_element(q, q + n);
  double sum = 0.0;
  for (int a = 0; a < n; ++a) {
    p[a] = std::exp((q[a] - best) / t);  // exponent <= 0: no overflow; the best action gives 1
    sum += p[a];
  }
  for (int a = 0; a < n; ++a) p[a] /= sum;
}

int boltzmannSample(const double* q, int n, double t, std::mt19937_64& rng) {
  double p[64];
  const int m = std::min(n, 64);
  boltzmannProbabilities(q, m, t, p);
  double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  for (int a = 0; a < m; ++a) {
    u -= p[a];
    if (u < 0.0) return a;
  }
  return m - 1;  // rounding: the last one
}

}  // namespace learning
}  // namespace yamabico_rl
