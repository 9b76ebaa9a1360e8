#pragma once
/**
 * @file latency_window.h
 * @brief The last `size` samples of a quantity (a latency [s]) and their percentiles, for diagnostics that
 * report p50 / p99 over a moving window (q_policy's camera stamp -> wheel command).
 */
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace yamabico_rl {

struct LatencyWindow {
  size_t size = 1000;       //!< samples kept
  std::vector<double> ring;
  size_t next = 0;
  uint64_t total = 0;       //!< samples added since the start

  void add(double x) {
    if (ring.size() < size) {
      ring.push_back(x);
    } else {
      ring[next] = x;
      next = (next + 1) % ring.size();
    }
    ++total;
  }
  /** @brief p in (0, 1]: the smallest sample with at least p of the window at or below it (0 when empty). */
  double percentile(double p) const {
    if (ring.empty()) return 0.0;
    std::vector<double> v = ring;
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::max(1.0, std::ceil(p * v.size()))) - 1);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
  }
};

}  // namespace yamabico_rl
