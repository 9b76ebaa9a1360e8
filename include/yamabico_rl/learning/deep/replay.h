#pragma once
/**
 * @file replay.h
 * @brief Experience replay for the deep learner: the decisions of several environments, each in its
 * own ring, sampled uniformly or by priority (Schaul et al. 2016) as multi-step transitions.
 *
 * Each environment's ring holds its decisions in order: the observation a decision was taken in, its
 * action, its reward, and how the episode went on (continues, ended in a terminal state, or was cut
 * short: then the next slot holds the final observation, to bootstrap from). A sample of slot t is the
 * n-step transition
 *   G = r_t + g r_t+1 + ... + g^(m-1) r_t+m-1,  bootstrap discount g^m from the observation m
 *   decisions later (m = n, or fewer when the episode ended before), 0 when it ended terminal,
 * with g the discount of one decision. A slot can be sampled once its n-step window is complete (n
 * more decisions, or the episode's end). Priorities: uniform (alpha = 0: every sampleable slot weighs
 * 1) or p = (|TD error| + eps)^alpha, new slots at the largest priority so far, with importance
 * weights (N P(i))^-beta / max. Sampling is stratified over the priority mass and deterministic for
 * the rng given.
 */
#include <cstdint>
#include <random>
#include <vector>

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief How the episode went on after a decision. */
enum class StepEnd : uint8_t { None = 0, Terminal = 1, Truncated = 2 };

/** @brief A sampled batch, row-major. */
struct ReplayBatch {
  int size = 0, dim = 0;
  std::vector<float> obs;        //!< size x dim
  std::vector<float> next_obs;   //!< size x dim (zeros where discount is 0)
  std::vector<int64_t> action;   //!< size
  std::vector<float> ret;        //!< size: the n-step discounted reward
  std::vector<float> discount;   //!< size: g^m, or 0 (terminal)
  std::vector<float> weight;     //!< size: importance weights (1 with uniform sampling)
  std::vector<int64_t> index;    //!< size: the slots, for updatePriorities
};

class ReplayBuffer {
 public:
  /**
   * @param envs environments (one ring each)
   * @param capacity slots in all (capacity / envs per ring)
   * @param dim floats per observation
   * @param n_step n of the multi-step return
   * @param gamma discount of one decision
   * @param alpha priority exponent (0: uniform)
   * @param eps added to |TD error|
   */
  ReplayBuffer(int envs, long long capacity, int dim, int n_step, double gamma, double alpha = 0.0, double eps = 1e-3);

  /**
   * @brief Appends a decision of environment `env`: taken in `obs`, `action`, rewarded `reward`,
   * followed by `end`; with StepEnd::Truncated, `final_obs` is the observation it ended in.
   */
  void add(int env, const float* obs, int action, float reward, StepEnd end, const float* final_obs = nullptr);
  /** @brief Slots that can be sampled now. */
  long long sampleable() const { return sampleable_; }
  /** @brief Decisions added since construction. */
  long long added() const { return added_; }
  int dim() const { return dim_; }

  /** @brief Samples `batch` transitions (with replacement); beta is the importance exponent. */
  void sample(int batch, std::mt19937_64& rng, double beta, ReplayBatch& out) const;
  /** @brief New priorities from the TD errors of a sampled batch (no-op with alpha 0). */
  void updatePriorities(const std::vector<int64_t>& index, const std::vector<float>& td_error);

  /** @brief The n-step return and bootstrap of one slot (tests): G, discount, and the bootstrap slot (-1 none). */
  void transition(int64_t slot, double& ret, double& discount, int64_t& next_slot) const;

 private:
  struct Ring {
    long long next = 0;               //!< slots written so far (position next % cap)
    std::vector<int64_t> pending;     //!< slots of the running episode whose window is open
  };
  int64_t slotOf(int env, long long i) const { return static_cast<int64_t>(env) * cap_ + (i % cap_); }
  int64_t write(int env, const float* obs, int action, float reward, StepEnd end, bool final_slot);
  void setPriority(int64_t slot, double p);
  double priorityOf(double td) const;

  int envs_, dim_, n_;
  long long cap_;  // per ring
  double gamma_, alpha_, eps_;
  std::vector<float> obs_;
  std::vector<int8_t> action_;
  std::vector<float> reward_;
  std::vector<uint8_t> end_;
  std::vector<uint8_t> final_;   //!< the slot holds a final observation only
  std::vector<Ring> rings_;
  size_t leaves_ = 1;
  std::vector<double> tree_;     //!< sum tree over the slots' priorities (0: not sampleable)
  double max_priority_ = 1.0;
  long long sampleable_ = 0;
  long long added_ = 0;
};

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
