#include "yamabico_rl/learning/deep/replay.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace yamabico_rl {
namespace learning {
namespace deep {

ReplayBuffer::ReplayBuffer(int envs, long long capacity, int dim, int n_step, double gamma, double alpha, double eps)
    : envs_(envs), dim_(dim), n_(n_step), cap_(envs > 0 ? capacity / envs : 0), gamma_(gamma), alpha_(alpha), eps_(eps) {
  if (envs < 1 || dim < 1 || n_step < 1) throw std::invalid_argument("replay: envs, dim and n_step must be positive");
  if (cap_ < n_step + 2) throw std::invalid_argument("replay: capacity too small for the environments and n_step");
  const size_t slots = static_cast<size_t>(envs) * static_cast<size_t>(cap_);
  obs_.assign(slots * static_cast<size_t>(dim), 0.0f);
  action_.assign(slots, 0);
  reward_.assign(slots, 0.0f);
  end_.assign(slots, 0);
  final_.assign(slots, 0);
  rings_.resize(static_cast<size_t>(envs));
  while (leaves_ < slots) leaves_ <<= 1;
  tree_.assign(2 * leaves_, 0.0);
}

void ReplayBuffer::setPriority(int64_t slot, double p) {
  size_t i = leaves_ + static_cast<size_t>(slot);
  const double old = tree_[i];
  if ((old > 0.0) != (p > 0.0)) sampleable_ += p > 0.0 ? 1 : -1;
  tree_[i] = p;
  for (i >>= 1; i >= 1; i >>= 1) tree_[i] = tree_[2 * i] + tree_[2 * i + 1];
}

double ReplayBuffer::priorityOf(double td) const {
  if (alpha_ <= 0.0) return 1.0;
  return std::pow(std::fabs(td) + eps_, alpha_);
}

int64_t ReplayBuffer::write(int env, const float* obs, int action, float reward, StepEnd end, bool final_slot) {
  Ring& r = rings_[static_cast<size_t>(env)];
  const long long i = r.next++;
  const int64_t slot = slotOf(env, i);
  // the slot that is overwritten can no longer be sampled (nor be waited on)
  setPriority(slot, 0.0);
  if (i >= cap_) {
    const long long old = i - cap_;
    r.pending.erase(std::remove(r.pending.begin(), r.pending.end(), old), r.pending.end());
  }
  std::memcpy(&obs_[static_cast<size_t>(slot) * static_cast<size_t>(dim_)], obs, sizeof(float) * static_cast<size_t>(dim_));
  action_[static_cast<size_t>(slot)] = static_cast<int8_t>(action);
  reward_[static_cast<size_t>(slot)] = reward;
  end_[static_cast<size_t>(slot)] = static_cast<uint8_t>(end);
  final_[static_cast<size_t>(slot)] = final_slot ? 1 : 0;
  return slot;
}

void ReplayBuffer::add(int env, const float* obs, int action, float reward, StepEnd end, const float* final_obs) {
  if (env < 0 || env >= envs_) throw std::out_of_range("replay: no environment " + std::to_string(env));
  if (end == StepEnd::Truncated && !final_obs) throw std::invalid_argument("replay: a truncated step needs its final observation");
  Ring& r = rings_[static_cast<size_t>(env)];
  const long long i = r.next;
  write(env, obs, action, reward, end, false);
  ++added_;
  r.pending.push_back(i);
  const double p = max_priority_;
  if (end != StepEnd::None) {
    for (long long k : r.pending) setPriority(slotOf(env, k), p);
    r.pending.clear();
    if (end == StepEnd::Truncated) write(env, final_obs, 0, 0.0f, StepEnd::None, true);
  } else if (static_cast<int>(r.pending.size()) > n_) {
    // slot i - n now has its n rewards and the observation n decisions later (slot i)
    setPriority(slotOf(env, r.pending.front()), p);
    r.pending.erase(r.pending.begin());
  }
}

void ReplayBuffer::transition(int64_t slot, double& ret, double& discount, int64_t& next_slot) const {
  const int env = static_cast<int>(slot / cap_);
  const long long pos = slot % cap_;
  ret = 0.0;
  double g = 1.0;
  for (int k = 0; k < n_; ++k) {
    const int64_t s = static_cast<int64_t>(env) * cap_ + (pos + k) % cap_;
    ret += g * reward_[static_cast<size_t>(s)];
    g *= gamma_;
    const StepEnd e = static_cast<StepEnd>(end_[static_cast<size_t>(s)]);
    if (e == StepEnd::Terminal) {
      discount = 0.0;
      next_slot = -1;
      return;
    }
    if (e == StepEnd::Truncated || k == n_ - 1) {
      discount = g;
      next_slot = static_cast<int64_t>(env) * cap_ + (pos + k + 1) % cap_;
      return;
    }
  }
}

void ReplayBuffer::sample(int batch, std::mt19937_64& rng, double beta, ReplayBatch& out) const {
  if (sampleable_ < 1) throw std::logic_error("replay: nothing to sample yet");
  out.size = batch;
  out.dim = dim_;
  const size_t d = static_cast<size_t>(dim_);
  out.obs.resize(static_cast<size_t>(batch) * d);
  out.next_obs.resize(static_cast<size_t>(batch) * d);
  out.action.resize(static_cast<size_t>(batch));
  out.ret.resize(static_cast<size_t>(batch));
  out.discount.resize(static_cast<size_t>(batch));
  out.weight.resize(static_cast<size_t>(batch));
  out.index.resize(static_cast<size_t>(batch));
  const double total = tree_[1];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double max_w = 0.0;
  for (int b = 0; b < batch; ++b) {
    double x = (b + u(rng)) * total / batch;
    size_t i = 1;
    while (i < leaves_) {
      const double left = tree_[2 * i];
      if (x < left || tree_[2 * i + 1] <= 0.0) {
        i = 2 * i;
      } else {
        x -= left;
        i = 2 * i + 1;
      }
    }
    // rounding can end on an empty leaf next to the mass: step to a sampleable neighbour
    while (tree_[i] <= 0.0 && i > leaves_) --i;
    while (tree_[i] <= 0.0 && i + 1 < 2 * leaves_) ++i;
    const int64_t slot = static_cast<int64_t>(i - leaves_);
    const size_t bb = static_cast<size_t>(b);
    out.index[bb] = slot;
    double ret = 0, disc = 0;
    int64_t next = -1;
    transition(slot, ret, disc, next);
    std::memcpy(&out.obs[bb * d], &obs_[static_cast<size_t>(slot) * d], sizeof(float) * d);
    if (next >= 0) {
      std::memcpy(&out.next_obs[bb * d], &obs_[static_cast<size_t>(next) * d], sizeof(float) * d);
    } else {
      std::fill(out.next_obs.begin() + static_cast<long>(bb * d), out.next_obs.begin() + static_cast<long>((bb + 1) * d), 0.0f);
    }
    out.action[bb] = action_[static_cast<size_t>(slot)];
    out.ret[bb] = static_cast<float>(ret);
    out.discount[bb] = static_cast<float>(disc);
    double w = 1.0;
    if (alpha_ > 0.0) {
      const double p = tree_[i] / total;
      w = std::pow(static_cast<double>(sampleable_) * p, -beta);
    }
    out.weight[bb] = static_cast<float>(w);
    max_w = std::max(max_w, w);
  }
  if (alpha_ > 0.0 && max_w > 0.0) {
    for (float& w : out.weight) w = static_cast<float>(w / max_w);
  }
}

void ReplayBuffer::updatePriorities(const std::vector<int64_t>& index, const std::vector<float>& td_error) {
  if (alpha_ <= 0.0) return;
  for (size_t k = 0; k < index.size() && k < td_error.size(); ++k) {
    const size_t leaf = leaves_ + static_cast<size_t>(index[k]);
    if (tree_[leaf] <= 0.0) continue;  // overwritten since it was sampled
    const double p = priorityOf(std::isfinite(td_error[k]) ? td_error[k] : 0.0);
    max_priority_ = std::max(max_priority_, p);
    setPriority(index[k], p);
  }
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
