// The deep learner's libtorch side: the update's targets (double Q, multi-step, terminal), the target
// network's updates, the plain forward pass against libtorch's, and the trainer's determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "yamabico_rl/learning/deep/deep_trainer.h"
#include "yamabico_rl/learning/deep/dqn_learner.h"
#include "yamabico_rl/learning/deep/q_function.h"
#include "yamabico_rl/learning/deep/replay.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning::deep;

namespace {
/** A replay memory of random decisions in `dim` dimensions. */
void fillRandom(ReplayBuffer& r, int dim, int decisions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> nd(0.0f, 1.0f);
  std::vector<float> x(static_cast<size_t>(dim)), fin(static_cast<size_t>(dim));
  for (int t = 0; t < decisions; ++t) {
    for (float& v : x) v = nd(rng);
    for (float& v : fin) v = nd(rng);
    const int k = static_cast<int>(rng() % 20);
    const StepEnd end = k == 0 ? StepEnd::Terminal : (k == 1 ? StepEnd::Truncated : StepEnd::None);
    r.add(0, x.data(), static_cast<int>(rng() % 9), k == 0 ? 1.0f : 0.0f, end, fin.data());
  }
}

float maxAllowed(const float* q, unsigned mask) { return q[maskedArgmax(q, 9, mask)]; }

bool sameParams(const MlpParams& a, const MlpParams& b) {
  if (a.hidden.size() != b.hidden.size()) return false;
  for (size_t i = 0; i < a.hidden.size(); ++i) {
    if (a.hidden[i].w != b.hidden[i].w || a.hidden[i].b != b.hidden[i].b) return false;
  }
  return a.head.w == b.head.w && a.head.b == b.head.b;
}
}  // namespace

TEST(DeepLearner, ThePlainForwardPassIsLibtorchs) {
  setTorchThreads(1);
  NetworkConfig net;
  net.hidden = "64,32";
  for (bool dueling : {false, true}) {
    net.dueling = dueling;
    DqnConfig dq;
    DqnLearner l(net, dq, 20, 5);
    QFunction q(l.params());
    std::mt19937_64 rng(2);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    std::vector<float> x(20 * 8);
    for (float& v : x) v = nd(rng);
    const std::vector<float> t = l.values(x, 8);
    for (int i = 0; i < 8; ++i) {
      float p[9];
      q.values(&x[static_cast<size_t>(i) * 20], p);
      for (int a = 0; a < 9; ++a) EXPECT_NEAR(p[a], t[static_cast<size_t>(i) * 9 + a], 1e-5) << "dueling " << dueling;
    }
  }
}

// The loss of a step is computed with the networks as they were before it: from them, the targets
// y = G + d Q_target(s', a*), with a* the online (double) or the target network's choice among the
// allowed actions, reproduce the loss to float precision.
TEST(DeepLearner, TargetsAreDoubleQMultiStepAndZeroAfterATerminalState) {
  setTorchThreads(1);
  const int dim = 6;
  for (bool dbl : {true, false}) {
    for (bool huber : {true, false}) {
      NetworkConfig net;
      net.hidden = "16";
      DqnConfig dq;
      dq.double_q = dbl;
      dq.huber = huber;
      dq.n_step = 3;
      dq.target_update = 1000000;  // the target network stays as it started
      dq.lr = 1e-2;
      dq.reverse_actions = false;
      DqnLearner l(net, dq, dim, 3);
      ReplayBuffer r(1, 1000, dim, dq.n_step, dq.decisionGamma());
      fillRandom(r, dim, 400, 4);
      std::mt19937_64 rng(8);
      ReplayBatch b;
      for (int k = 0; k < 30; ++k) {  // the online network moves away from the target
        r.sample(32, rng, 0.4, b);
        l.update(b);
      }
      r.sample(32, rng, 0.4, b);
      QFunction on(l.params()), tg(l.targetParams());
      const unsigned mask = dq.actionMask();
      double expect = 0.0;
      bool saw_terminal = false, saw_bootstrap = false;
      for (int i = 0; i < b.size; ++i) {
        const size_t k = static_cast<size_t>(i);
        float qs[9], qn_on[9], qn_tg[9];
        on.values(&b.obs[k * dim], qs);
        on.values(&b.next_obs[k * dim], qn_on);
        tg.values(&b.next_obs[k * dim], qn_tg);
        const int pick = dbl ? maskedArgmax(qn_on, 9, mask) : maskedArgmax(qn_tg, 9, mask);
        if (!dbl) {
          EXPECT_EQ(qn_tg[pick], maxAllowed(qn_tg, mask));
        }
        const double y = b.ret[k] + b.discount[k] * qn_tg[pick];
        saw_terminal |= b.discount[k] == 0.0f;
        saw_bootstrap |= b.discount[k] > 0.0f;
        const double td = qs[b.action[k]] - y;
        expect += huber ? (std::fabs(td) < 1 ? 0.5 * td * td : std::fabs(td) - 0.5) : 0.5 * td * td;
      }
      expect /= b.size;
      const UpdateStats st = l.update(b);
      EXPECT_NEAR(st.loss, expect, 1e-4 * (1 + expect)) << "double " << dbl << " huber " << huber;
      EXPECT_TRUE(saw_terminal && saw_bootstrap) << "the batch should hold both kinds";
    }
  }
}

TEST(DeepLearner, TheTargetNetworkIsCopiedEveryTargetUpdateSteps) {
  setTorchThreads(1);
  NetworkConfig net;
  net.hidden = "8";
  DqnConfig dq;
  dq.target_update = 5;
  DqnLearner l(net, dq, 4, 1);
  EXPECT_TRUE(sameParams(l.params(), l.targetParams())) << "both start equal";
  const MlpParams start = l.targetParams();
  ReplayBuffer r(1, 1000, 4, 1, 0.99);
  fillRandom(r, 4, 200, 2);
  std::mt19937_64 rng(1);
  ReplayBatch b;
  for (int k = 1; k <= 12; ++k) {
    r.sample(16, rng, 0.4, b);
    l.update(b);
    if (k % 5 == 0) {
      EXPECT_TRUE(sameParams(l.params(), l.targetParams())) << "copied at step " << k;
    } else {
      EXPECT_FALSE(sameParams(l.params(), l.targetParams())) << "step " << k;
    }
    if (k < 5) {
      EXPECT_TRUE(sameParams(start, l.targetParams())) << "moved before its copy at " << k;
    }
  }
  // soft updates: target <- (1 - tau) target + tau online, every step
  dq.target_update = 0;
  dq.tau = 0.25;
  DqnLearner s(net, dq, 4, 1);
  const MlpParams t0 = s.targetParams();
  r.sample(16, rng, 0.4, b);
  s.update(b);
  const MlpParams on = s.params(), t1 = s.targetParams();
  for (size_t i = 0; i < t1.head.w.size(); ++i) {
    EXPECT_NEAR(t1.head.w[i], 0.75f * t0.head.w[i] + 0.25f * on.head.w[i], 1e-6);
  }
}

TEST(DeepLearner, LearnsTheReturnOfASimpleChain) {
  // two observations: A (reward 0, then B) and B (reward 1, terminal): Q(A) -> gamma, Q(B) -> 1
  setTorchThreads(1);
  NetworkConfig net;
  net.hidden = "16";
  DqnConfig dq;
  dq.n_step = 1;
  dq.gamma = 0.9;
  dq.lr = 3e-3;
  dq.target_update = 50;
  dq.reverse_actions = true;
  DqnLearner l(net, dq, 2, 1);
  ReplayBuffer r(1, 1000, 2, 1, dq.decisionGamma());
  const float A[2] = {1, 0}, B[2] = {0, 1};
  for (int e = 0; e < 100; ++e) {
    for (int a = 0; a < 9; ++a) {
      r.add(0, A, a, 0.0f, StepEnd::None);
      r.add(0, B, a, 1.0f, StepEnd::Terminal);
    }
  }
  std::mt19937_64 rng(1);
  ReplayBatch b;
  for (int k = 0; k < 1500; ++k) {
    r.sample(32, rng, 0.4, b);
    l.update(b);
  }
  QFunction q(l.params());
  float qa[9], qb[9];
  q.values(A, qa);
  q.values(B, qb);
  for (int a = 0; a < 9; ++a) {
    EXPECT_NEAR(qb[a], 1.0f, 0.05f);
    EXPECT_NEAR(qa[a], 0.9f, 0.05f);
  }
}

// The trained weights depend on the seed, the configuration and the environment count only: not on
// the collector threads (0: one thread does everything; 1: a collector beside the learner).
TEST(DeepTrainer, IsDeterministicForASeedWhateverTheThreads) {
  DeepSetup s;
  s.deep.network.hidden = "32";
  s.deep.train.envs = 3;
  s.deep.train.round_decisions = 8;
  s.deep.train.max_decisions = 1500;
  s.deep.train.progress_interval = 1e6;
  s.deep.dqn.learning_starts = 300;
  s.deep.dqn.eps_decay = 1000;
  s.deep.dqn.train_every = 4;
  s.deep.dqn.target_update = 50;
  s.deep.check();
  s.deep.train.threads = 0;
  const DeepTrainResult a = trainDeep(s);
  s.deep.train.threads = 1;
  const DeepTrainResult b = trainDeep(s);
  s.deep.train.threads = 2;
  const DeepTrainResult c = trainDeep(s);
  EXPECT_EQ(a.summary.decisions, 1512) << "whole rounds of 3 x 8 decisions up to the limit";
  EXPECT_GT(a.summary.updates, 250);
  EXPECT_TRUE(sameParams(a.net, b.net)) << "one thread against a collector thread";
  EXPECT_TRUE(sameParams(a.net, c.net)) << "one thread against two collector threads";
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].outcome, b.curve[i].outcome);
    EXPECT_EQ(a.curve[i].steps, b.curve[i].steps);
  }
  s.deep.train.seed = 2;
  const DeepTrainResult d = trainDeep(s);
  EXPECT_FALSE(sameParams(a.net, d.net)) << "another seed, the same weights";
}
