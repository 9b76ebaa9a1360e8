#pragma once
// What the deep learner's tests share: a temporary directory, a random network, a model and a small map.
#include <cstdlib>
#include <random>
#include <string>
#include <vector>
#include <unistd.h>

#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/deep/observation_encoder.h"
#include "yamabico_rl/learning/deep/q_function.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace learning {
namespace deep {
namespace test_support {

inline std::string tempDir() {
  char tmpl[] = "/tmp/test_deep_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? d : "/tmp";
}

inline std::vector<float> obsOf(float v, int dim) { return std::vector<float>(static_cast<size_t>(dim), v); }

/** A random network for `inputs` inputs. */
inline MlpParams randomNet(int inputs, const std::vector<int>& hidden, bool dueling, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  auto layer = [&](int in, int out) {
    DenseLayer l;
    l.in = in;
    l.out = out;
    l.w.resize(static_cast<size_t>(in) * out);
    l.b.resize(static_cast<size_t>(out));
    for (float& v : l.w) v = u(rng);
    for (float& v : l.b) v = u(rng);
    return l;
  };
  MlpParams p;
  int in = inputs;
  for (int h : hidden) {
    p.hidden.push_back(layer(in, h));
    in = h;
  }
  p.head = layer(in, 9);
  p.dueling = dueling;
  if (dueling) p.value = layer(in, 1);
  return p;
}

inline DeepSetup defaultSetup() {
  DeepSetup s;
  s.deep.check();
  return s;
}

inline DeepModel modelFor(const DeepSetup& s, uint64_t seed) {
  const DeepPerception p(s.sim, s.tracker, s.deep.observation, decisionLimit(s.sim, s.deep.dqn));
  DeepModel m;
  m.layout = p.layout();
  m.net = randomNet(m.layout.size(), s.deep.network.hiddenSizes(), s.deep.network.dueling, seed);
  m.config_yaml = deepSetupToYaml(s);
  return m;
}

/** A small Kohonen map (the one a deep policy directory names for the quantizer). */
inline sonar::KohonenMap testMap() {
  sonar::KohonenMap map(4, 2, sonar::Topology::kRectangular, 7, 2.5);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  Eigen::MatrixXd w(8, 7);
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 7; ++j) w(i, j) = u(rng);
  }
  map.setWeights(w);
  return map;
}

}  // namespace test_support
}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
