#pragma once
/**
 * @file explorer.h
 * @brief The paper's "exploration in the environment": random wheel commands, each held for a
 * random number of control periods so the robot covers the field instead of jittering in place.
 * Seeded. Used by the exploration node of sim.launch and by `./yamabico explore`.
 */
#include <cstdint>
#include <random>

#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace sim {

struct ExplorerConfig {
  int min_hold = 1;             //!< fewest control periods a command is held
  int max_hold = 8;             //!< most control periods a command is held
  double forward_bias = 0.5;    //!< [-] probability of drawing (+1, +1) instead of a uniform action

  template <class V>
  void visit(V& v) {
    v("min_hold", min_hold, 1, 10000, "fewest periods a command is held");
    v("max_hold", max_hold, 1, 10000, "most periods a command is held");
    v("forward_bias", forward_bias, 0.0, 1.0, "[-] probability of driving straight on");
  }
};

class RandomExplorer {
 public:
  RandomExplorer(const ExplorerConfig& config, uint64_t seed) : config_(config), rng_(seed) {}

  /** @brief The command for the next control period. */
  WheelLevels next() {
    if (hold_ <= 0) {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      if (u(rng_) < config_.forward_bias) {
        current_ = WheelLevels{1, 1};
      } else {
        std::uniform_int_distribution<int> level(-1, 1);
        current_ = WheelLevels{level(rng_), level(rng_)};
      }
      std::uniform_int_distribution<int> hold(config_.min_hold, std::max(config_.min_hold, config_.max_hold));
      hold_ = hold(rng_);
    }
    --hold_;
    return current_;
  }
  /** @brief Forget the held command (a new episode). */
  void restart() { hold_ = 0; }

 private:
  ExplorerConfig config_;
  std::mt19937_64 rng_;
  WheelLevels current_;
  int hold_ = 0;
};

}  // namespace sim
}  // namespace yamabico_rl
