#pragma once
/**
 * @file q_function.h
 * @brief The Q network's weights and its forward pass in plain C++ (no libtorch): what acting needs,
 * in the trainer's collectors, in `evaluate` and in the policy node. Training (deep/dqn_learner.h)
 * runs the same network in libtorch and hands its weights over as MlpParams.
 *
 * The network: hidden layers h_i = relu(W_i h_{i-1} + b_i) from the encoded observation h_0, then a
 * linear head to the 9 action values; with `dueling`, a value head v (1) and an advantage head a (9)
 * give q = v + a - mean(a).
 */
#include <string>
#include <vector>

namespace yamabico_rl {
namespace learning {
namespace deep {

/** @brief One dense layer: out x in weights (row-major) and out biases. */
struct DenseLayer {
  int in = 0, out = 0;
  std::vector<float> w;
  std::vector<float> b;
};

struct MlpParams {
  std::vector<DenseLayer> hidden;
  DenseLayer head;   //!< action values, or advantages when dueling
  bool dueling = false;
  DenseLayer value;  //!< dueling only

  int inputs() const { return hidden.empty() ? head.in : hidden.front().in; }
  /** @brief "" when the layers chain (each input the previous output) and end in `actions` values. */
  std::string shapeError(int inputs, int actions) const;
  /** @brief Every weight in order (hidden..., head, value), each layer w then b. */
  long long parameterCount() const;
};

/** @brief The forward pass over MlpParams; one object per thread (it keeps scratch buffers). */
class QFunction {
 public:
  QFunction() = default;
  explicit QFunction(MlpParams p) { setParams(std::move(p)); }
  void setParams(MlpParams p);
  const MlpParams& params() const { return p_; }
  int inputs() const { return p_.inputs(); }
  int actions() const { return p_.head.out; }
  /** @brief The action values of one observation (inputs() floats) into q (actions() floats). */
  void values(const float* x, float* q);
  /** @brief The allowed action (bit a of `mask`) with the largest value; the lowest index on ties. */
  int greedy(const float* x, unsigned mask);

 private:
  MlpParams p_;
  std::vector<std::vector<float>> wt_;  //!< each layer's weights transposed (in x out)
  std::vector<float> a_, b_, q_;
};

/** @brief argmax over the allowed actions (bit a of `mask`) of q[0..n); the lowest index on ties. */
int maskedArgmax(const float* q, int n, unsigned mask);

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
