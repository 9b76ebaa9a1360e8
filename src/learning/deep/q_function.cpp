#include "yamabico_rl/learning/deep/q_function.h"

#include <algorithm>
#include <limits>

namespace yamabico_rl {
namespace learning {
namespace deep {

namespace {
/** y = W x + b (relu), with W stored transposed (in x out): the inner loop runs over independent
 *  outputs (vectorised without reassociating sums), and zero inputs (ReLU, one-hot) are skipped.
 *  Compiled for AVX2 with FMA besides the baseline; the CPU picks at load time. */
__attribute__((target_clones("avx2,fma", "default"))) void dense(const std::vector<float>& wt, const DenseLayer& l, const float* __restrict x, float* __restrict y, bool relu) {
  const int out = l.out;
  std::copy(l.b.begin(), l.b.end(), y);
  const float* __restrict w = wt.data();
  for (int i = 0; i < l.in; ++i, w += out) {
    const float xi = x[i];
    if (xi == 0.0f) continue;
    for (int o = 0; o < out; ++o) y[o] += w[o] * xi;
  }
  if (relu) {
    for (int o = 0; o < out; ++o) y[o] = y[o] < 0.0f ? 0.0f : y[o];
  }
}

std::vector<float> transposed(const DenseLayer& l) {
  std::vector<float> t(l.w.size());
  for (int o = 0; o < l.out; ++o) {
    for (int i = 0; i < l.in; ++i) t[static_cast<size_t>(i) * l.out + o] = l.w[static_cast<size_t>(o) * l.in + i];
  }
  return t;
}

std::string layerError(const DenseLayer& l, const std::string& name, int in) {
  if (l.in != in) {
    return name + " takes " + std::to_string(l.in) + " inputs where " + std::to_string(in) + " come in";
  }
  if (l.out < 1 || static_cast<long long>(l.w.size()) != static_cast<long long>(l.in) * l.out ||
      static_cast<int>(l.b.size()) != l.out) {
    return name + " has weights of the wrong size";
  }
  return "";
}
}  // namespace

std::string MlpParams::shapeError(int inputs, int actions) const {
  int in = inputs;
  for (size_t i = 0; i < hidden.size(); ++i) {
    const std::string e = layerError(hidden[i], "hidden layer " + std::to_string(i), in);
    if (!e.empty()) return e;
    in = hidden[i].out;
  }
  std::string e = layerError(head, "the head", in);
  if (!e.empty()) return e;
  if (head.out != actions) return "the head gives " + std::to_string(head.out) + " values, not " + std::to_string(actions);
  if (dueling) {
    e = layerError(value, "the value head", in);
    if (!e.empty()) return e;
    if (value.out != 1) return "the value head gives " + std::to_string(value.out) + " values, not 1";
  }
  return "";
}

long long MlpParams::parameterCount() const {
  long long n = 0;
  for (const DenseLayer& l : hidden) n += static_cast<long long>(l.w.size() + l.b.size());
  n += static_cast<long long>(head.w.size() + head.b.size());
  if (dueling) n += static_cast<long long>(value.w.size() + value.b.size());
  return n;
}

void QFunction::setParams(MlpParams p) {
  p_ = std::move(p);
  wt_.clear();
  for (const DenseLayer& l : p_.hidden) wt_.push_back(transposed(l));
  wt_.push_back(transposed(p_.head));
  if (p_.dueling) wt_.push_back(transposed(p_.value));
  int widest = p_.inputs();
  for (const DenseLayer& l : p_.hidden) widest = std::max(widest, l.out);
  a_.assign(static_cast<size_t>(widest), 0.0f);
  b_.assign(static_cast<size_t>(widest), 0.0f);
  q_.assign(static_cast<size_t>(std::max(1, p_.head.out)), 0.0f);
}

void QFunction::values(const float* x, float* q) {
  const float* in = x;
  float* buf[2] = {a_.data(), b_.data()};
  int k = 0;
  size_t layer = 0;
  for (const DenseLayer& l : p_.hidden) {
    dense(wt_[layer++], l, in, buf[k], true);
    in = buf[k];
    k ^= 1;
  }
  dense(wt_[layer++], p_.head, in, q, false);
  if (p_.dueling) {
    float v = 0.0f;
    dense(wt_[layer], p_.value, in, &v, false);
    float mean = 0.0f;
    for (int a = 0; a < p_.head.out; ++a) mean += q[a];
    mean /= static_cast<float>(p_.head.out);
    for (int a = 0; a < p_.head.out; ++a) q[a] = v + q[a] - mean;
  }
}

int QFunction::greedy(const float* x, unsigned mask) {
  values(x, q_.data());
  return maskedArgmax(q_.data(), p_.head.out, mask);
}

int maskedArgmax(const float* q, int n, unsigned mask) {
  int best = -1;
  float bv = -std::numeric_limits<float>::infinity();
  for (int a = 0; a < n; ++a) {
    if (!(mask & (1u << a))) continue;
    if (best < 0 || q[a] > bv) {
      best = a;
      bv = q[a];
    }
  }
  return best < 0 ? 0 : best;
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
