#pragma once
/**
 * @file dqn_learner.h
 * @brief The learning side of the deep Q-learner, on libtorch (CPU, one thread): the online and the
 * target network, Adam, and one gradient step per call on a replay batch:
 *   y = G + d * Q_target(s', a*),  a* = argmax_a' Q_online(s', a') (double Q) or argmax of Q_target,
 * over the allowed actions, d the batch's bootstrap discount (0 after a terminal state); loss Huber
 * (or squared) of Q_online(s, a) - y, weighted by the importance weights; gradient norm clipped.
 * The target network is copied every target_update steps, or follows by Polyak averaging (tau).
 *
 * This header includes no libtorch header (the library yamabico_deep links it); the weights go out
 * and in as MlpParams (deep/q_function.h), which the plain forward pass runs.
 */
#include <cstdint>
#include <memory>
#include <vector>

#include "yamabico_rl/learning/deep/deep_config.h"
#include "yamabico_rl/learning/deep/q_function.h"
#include "yamabico_rl/learning/deep/replay.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief Sets libtorch's intra- and inter-op threads and OpenBLAS's to `threads` (call before any torch work). */
void setTorchThreads(int threads);

struct UpdateStats {
  double loss = 0.0;
  double mean_q = 0.0;
};

class DqnLearner {
 public:
  /**
   * @brief A fresh network for `inputs` inputs, initialised from `seed` (libtorch's default init).
   * With threads = 2 each step's batch is split in halves, the second half's loss and gradient computed
   * on a replica of the networks on a second thread and added (the same step up to float rounding:
   * deterministic for a thread count, not equal across counts).
   */
  DqnLearner(const NetworkConfig& net, const DqnConfig& dqn, int inputs, uint64_t seed, int threads = 1);
  ~DqnLearner();
  DqnLearner(const DqnLearner&) = delete;
  DqnLearner& operator=(const DqnLearner&) = delete;

  /** @brief One gradient step; the batch's TD errors go to `td_error` (for the priorities). */
  UpdateStats update(const ReplayBatch& batch, std::vector<float>* td_error = nullptr);
  /** @brief Sets Adam's learning rate for the following steps. */
  void setLearningRate(double lr);
  /** @brief Gradient steps done. */
  long long updates() const;
  /** @brief The online network's weights. */
  MlpParams params() const;
  /** @brief The target network's weights. */
  MlpParams targetParams() const;
  /** @brief Replaces both networks' weights (a fine-tune start, tests). */
  void setParams(const MlpParams& p);
  /** @brief Action values of the online network for `n` observations (n x inputs, row-major), via libtorch. */
  std::vector<float> values(const std::vector<float>& obs, int n) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
