// The trainer's learning loop and the learner's options: determinism (same seed -> same table, with one
// worker and with two), the per-state temperature schedule, the learning-rate schedule, experience
// replay on hand-computed examples, what ends a repeated action, and the configuration checks.
#include <gtest/gtest.h>

#include <cmath>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/learning/baseline.h"
#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/trainer.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning;

namespace {

/** A small fixed 4 x 2 map (8 far-zone states): fast, and independent of the exploration. */
sonar::KohonenMap smallMap() {
  sonar::KohonenMap m(4, 2, sonar::Topology::kRectangular, 7, 2.5);
  Eigen::MatrixXd w(8, 7);
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 7; ++c) w(r, c) = 0.1 + 0.8 * std::fmod(0.37 * (r + 1) * (c + 2), 1.0);
  }
  m.setWeights(w);
  return m;
}

TrainSetup tinySetup(int episodes, int workers) {
  TrainSetup s;
  s.train.seed = 7;
  s.train.workers = workers;
  s.train.max_episodes = episodes;
  s.train.max_seconds = 1e6;  // the episode count stops it: wall time must not change the result
  s.train.progress_interval = 1e6;
  s.sim.max_steps = 80;       // short episodes keep the test fast
  return s;
}

QTable runLearn(const TrainSetup& s, TrainSummary* summary_out = nullptr, std::vector<CurvePoint>* curve_out = nullptr) {
  const sonar::KohonenMap map = smallMap();
  QTable q(vision::kNumVisionStates * (map.nodeCount() + sonar::kNearCodes), kNumActions, s.train.learn.initial_q);
  std::vector<CurvePoint> curve;
  TrainSummary summary;
  learn(s, map, q, curve, summary);
  if (summary_out) *summary_out = summary;
  if (curve_out) *curve_out = curve;
  return q;
}

}  // namespace

TEST(Trainer, SameSeedGivesTheSameTableOneWorker) {
  TrainSetup s = tinySetup(12, 1);
  TrainSummary a_sum;
  std::vector<CurvePoint> curve;
  const QTable a = runLearn(s, &a_sum, &curve);
  const QTable b = runLearn(s);
  EXPECT_TRUE(a == b);
  EXPECT_GT(a.touched(), 0);  // it did learn something
  EXPECT_EQ(a_sum.episodes, 12);
  ASSERT_EQ(curve.size(), 12u);
  s.train.seed = 8;
  EXPECT_FALSE(runLearn(s) == a);  // and the seed matters
}

TEST(Trainer, SameSeedGivesTheSameTableTwoWorkers) {
  TrainSetup s = tinySetup(12, 2);
  s.train.learn.boltzmann.schedule = "visits";
  s.train.learn.replay_episodes = 3;
  s.train.learn.repeat_scope = "vision_zone";
  const QTable a = runLearn(s);
  const QTable b = runLearn(s);
  EXPECT_TRUE(a == b);
  EXPECT_GT(a.touched(), 0);
}

TEST(Trainer, ABatchGivesTheSameTableWhateverTheNumberOfThreads) {
  // 13 episodes in batches of 4 (the last one of 1): one thread runs them in turn, three share them
  // out as each becomes free; the table and the curve must not depend on which thread ran what.
  TrainSetup s = tinySetup(13, 1);
  s.train.batch = 4;
  s.sim.sonar.noise_stddev = 0.02;  // with sensor noise, which must follow the episode, not the thread
  s.sim.sonar.dropout_prob = 0.05;
  s.sim.camera.noise_stddev = 8.0;
  s.train.learn.lambda = 0.9;
  s.train.learn.boltzmann.schedule = "visits";
  std::vector<CurvePoint> one_curve, three_curve;
  const QTable one = runLearn(s, nullptr, &one_curve);
  s.train.workers = 3;
  TrainSummary three_sum;
  const QTable three = runLearn(s, &three_sum, &three_curve);
  EXPECT_TRUE(one == three);
  EXPECT_GT(one.touched(), 0);
  ASSERT_EQ(one_curve.size(), three_curve.size());
  for (size_t i = 0; i < one_curve.size(); ++i) {
    EXPECT_EQ(one_curve[i].outcome, three_curve[i].outcome) << "episode " << i;
    EXPECT_EQ(one_curve[i].steps, three_curve[i].steps) << "episode " << i;
    EXPECT_EQ(one_curve[i].decisions, three_curve[i].decisions) << "episode " << i;
    EXPECT_EQ(one_curve[i].temperature, three_curve[i].temperature) << "episode " << i;
  }
  EXPECT_EQ(three_sum.episodes, 13);  // the last batch is cut short
  EXPECT_EQ(one_curve.size(), 13u);
  // A batch on a frozen table is not the online rule: a batch of 1 gives another table.
  s.train.batch = 1;
  s.train.workers = 1;
  EXPECT_FALSE(runLearn(s) == one);
}

TEST(Trainer, OptionsLeaveTheOnlinePathDeterministic) {
  TrainSetup s = tinySetup(10, 1);
  s.train.learn.alpha = 0.5;
  s.train.learn.alpha_min = 0.05;
  s.train.learn.collision_reward = -0.5;
  s.train.learn.boltzmann.schedule = "visits";
  s.train.learn.replay_episodes = 4;
  EXPECT_TRUE(runLearn(s) == runLearn(s));
}

TEST(QLearner, OnlineUpdateCountsAndSampleAverageRate) {
  QTable q(3, 9);
  LearnConfig c;
  c.lambda = 0.0;  // one-step updates, online
  c.alpha = 0.5;
  c.alpha_min = 0.1;
  c.gamma = 0.5;
  QLearner l(q, c);
  // First update of (0, 2): rate min(0.5, 1/1) = 0.5; reward 1, terminal: 0.5.
  Transition t{0, 2, 1.0, 1, true, 1};
  l.update(t);
  EXPECT_NEAR(q.q(0, 2), 0.5, 1e-12);
  // Second update: rate min(0.5, 1/2) = 0.5 again: 0.5 * 0.5 + 0.5 * 1 = 0.75. Third: 1/3: 0.75 + (1 - 0.75) / 3.
  l.update(t);
  EXPECT_NEAR(q.q(0, 2), 0.75, 1e-12);
  l.update(t);
  EXPECT_NEAR(q.q(0, 2), 0.75 + 0.25 / 3.0, 1e-12);
  EXPECT_EQ(l.visits()[0], 3u);
  EXPECT_EQ(l.updates()[0 * 9 + 2], 3u);
  EXPECT_DOUBLE_EQ(learningRate(c, 100), 0.1);  // floor
  c.alpha_min = 0.0;
  EXPECT_DOUBLE_EQ(learningRate(c, 100), 0.5);  // constant rate
}

TEST(QLearner, ReplayPropagatesTheRewardBackwardsOnHandComputedValues) {
  // An episode s0 -(a1)-> s1 -(a4)-> s2 -(a8)-> target: online, only the last update sees the reward.
  const std::vector<Transition> ep = {{0, 1, 0.0, 1, false, 1}, {1, 4, 0.0, 2, false, 1}, {2, 8, 1.0, 2, true, 1}};
  LearnConfig c;
  c.lambda = 0.0;  // one-step updates, online, then the replay passes
  c.alpha = 0.5;
  c.gamma = 0.9;
  c.discount_per_period = true;
  {
    QTable q(3, 9);
    QLearner l(q, c);
    for (const auto& t : ep) l.update(t);
    l.endEpisode(ep);  // replay_episodes = 0: nothing more
    EXPECT_DOUBLE_EQ(q.q(0, 1), 0.0);
    EXPECT_DOUBLE_EQ(q.q(1, 4), 0.0);
    EXPECT_DOUBLE_EQ(q.q(2, 8), 0.5);
  }
  c.replay_episodes = 1;
  QTable q(3, 9);
  QLearner l(q, c);
  for (const auto& t : ep) l.update(t);
  l.endEpisode(ep);
  // Replay, last to first: Q(2,8) = 0.5 + 0.5 (1 - 0.5) = 0.75; Q(1,4) = 0.5 * 0.9 * 0.75 = 0.3375;
  // Q(0,1) = 0.5 * 0.9 * 0.3375 = 0.151875.
  EXPECT_NEAR(q.q(2, 8), 0.75, 1e-12);
  EXPECT_NEAR(q.q(1, 4), 0.3375, 1e-12);
  EXPECT_NEAR(q.q(0, 1), 0.151875, 1e-12);
  EXPECT_EQ(l.visits()[2], 1u);  // replays are not counted as decisions
}

TEST(QLearner, LambdaReturnsOnHandComputedValues) {
  // s0 -(a1)-> s1 -(a4)-> s2 -(a8)-> target, two periods each for the first two decisions.
  const std::vector<Transition> ep = {{0, 1, 0.0, 1, false, 2}, {1, 4, 0.0, 2, false, 2}, {2, 8, 1.0, 2, true, 1}};
  LearnConfig c;
  c.alpha = 0.5;
  c.gamma = 0.9;
  c.discount_per_period = true;
  c.lambda = 0.8;
  QTable q(3, 9);
  q.set(1, 4, 0.4);  // values before the episode: the returns bootstrap on them
  q.set(2, 8, 0.2);
  QLearner l(q, c);
  for (const auto& t : ep) l.update(t);  // lambda > 0: nothing changes online ...
  EXPECT_DOUBLE_EQ(q.q(2, 8), 0.2);
  EXPECT_EQ(l.visits()[0], 1u);           // ... but the decisions are counted
  l.endEpisode(ep);
  // G2 = 1 (terminal); G1 = 0 + 0.81 (0.2 * 0.2 + 0.8 * 1) = 0.6804; G0 = 0.81 (0.2 * 0.4 + 0.8 * 0.6804).
  const double g1 = 0.81 * (0.2 * 0.2 + 0.8 * 1.0);
  const double g0 = 0.81 * (0.2 * 0.4 + 0.8 * g1);
  EXPECT_NEAR(q.q(2, 8), 0.2 + 0.5 * (1.0 - 0.2), 1e-12);
  EXPECT_NEAR(q.q(1, 4), 0.4 + 0.5 * (g1 - 0.4), 1e-12);
  EXPECT_NEAR(q.q(0, 1), 0.5 * g0, 1e-12);
  // The policy node's learn mode applies an episode with the free function: the same table.
  QTable q2(3, 9);
  q2.set(1, 4, 0.4);
  q2.set(2, 8, 0.2);
  applyLambdaReturns(q2, c, ep);
  EXPECT_TRUE(q2 == q);
  // A timeout bootstraps on the best value of the state it stopped in: G = r + g max_a Q(s', a).
  QTable t(2, 9);
  t.set(1, 3, 0.5);
  QLearner lt(t, c);
  const std::vector<Transition> to = {{0, 0, 0.0, 1, false, 1}};
  lt.update(to[0]);
  lt.endEpisode(to);
  EXPECT_NEAR(t.q(0, 0), 0.5 * 0.9 * 0.5, 1e-12);
}

TEST(LearnConfig, WithoutReverseActionsTheThreeBackwardMovesAreMasked) {
  LearnConfig c;
  c.reverse_actions = true;
  EXPECT_EQ(c.actionMask(), 0x1FFu);  // the paper: all 9
  c.reverse_actions = false;
  const unsigned m = c.actionMask();
  for (int a = 0; a < kNumActions; ++a) {
    const std::string name = actionName(a);
    const bool backward = name == "Bw/Bw" || name == "Bw/St" || name == "St/Bw";
    EXPECT_EQ(((m >> a) & 1u) == 0, backward) << name;
  }
}

TEST(LearnConfig, TimeoutTerminalDecidesWhetherATimeoutBootstraps) {
  LearnConfig c;
  c.timeout_terminal = false;
  EXPECT_TRUE(c.terminalOutcome(sim::Outcome::Success));
  EXPECT_TRUE(c.terminalOutcome(sim::Outcome::Collision));
  EXPECT_FALSE(c.terminalOutcome(sim::Outcome::Timeout));
  EXPECT_FALSE(c.terminalOutcome(sim::Outcome::None));
  c.timeout_terminal = true;
  EXPECT_TRUE(c.terminalOutcome(sim::Outcome::Timeout));
  EXPECT_FALSE(c.terminalOutcome(sim::Outcome::None));
  EXPECT_FALSE(c.terminalOutcome(sim::Outcome::Reset));
}

TEST(QController, SamplingNeverPicksAMaskedAction) {
  QTable q(1, 9);
  q.set(0, 0, 1.0);  // by far the best, but masked
  q.set(0, 8, 0.5);
  LearnConfig c;
  c.reverse_actions = false;
  q.setAllowed(c.actionMask());
  QController ctl(q, BoltzmannConfig(), 0.2);
  Observation obs;
  obs.state = 0;
  std::mt19937_64 rng(9);
  int counts[9] = {0};
  for (int i = 0; i < 6000; ++i) ++counts[ctl.act(obs, rng)];
  for (int a : {0, 1, 3}) EXPECT_EQ(counts[a], 0);
  // the softmax over the 6 allowed: exp(0.5 / 0.2) against 5 x exp(0)
  const double p8 = std::exp(2.5) / (std::exp(2.5) + 5.0);
  EXPECT_NEAR(counts[8] / 6000.0, p8, 0.03);
  ctl.setTemperature(0.0);
  EXPECT_EQ(ctl.act(obs, rng), 8);
}

TEST(QController, VisitsScheduleGivesEachStateItsOwnTemperature) {
  QTable q(2, 9);
  BoltzmannConfig b;
  b.schedule = "visits";
  b.t_start = 1.0;
  b.t_decay = 0.5;
  b.t_min = 0.01;
  QController c(q, b, 1.0);
  EXPECT_DOUBLE_EQ(c.stateTemperature(0), 1.0);  // no counts given: the fixed temperature
  std::vector<std::uint32_t> visits = {0, 3};
  c.setVisits(&visits);
  EXPECT_DOUBLE_EQ(c.stateTemperature(0), 1.0);
  EXPECT_DOUBLE_EQ(c.stateTemperature(1), 0.125);
  visits[1] = 100;
  EXPECT_DOUBLE_EQ(c.stateTemperature(1), 0.01);
  c.setTemperature(0.0);  // greedy stays greedy
  EXPECT_DOUBLE_EQ(c.stateTemperature(1), 0.0);
  b.schedule = "episodes";
  QController e(q, b, 0.3);
  e.setVisits(&visits);
  EXPECT_DOUBLE_EQ(e.stateTemperature(1), 0.3);
}

TEST(Decision, RepeatScopeDecidesWhatEndsARepeatedAction) {
  const StateSpace sp(11, 8 + 128);  // sonar states 0..7 far, 8..135 near
  LearnConfig c;
  c.repeat_scope = "state";
  c.max_repeat = 5;
  EXPECT_TRUE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 2), 1));
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 2), 5));  // max_repeat
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 4), 1));  // "state": any change
  c.repeat_scope = "vision_zone";
  EXPECT_TRUE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 4), 1));   // far node to far node
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 2), sp.index(4, 2), 1));  // vision change
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 9), 1));  // far -> near
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 9), sp.index(3, 10), 1)); // near code change
  c.repeat_until_change = false;
  EXPECT_FALSE(decisionHolds(c, sp, sp.index(3, 2), sp.index(3, 2), 1));
}

TEST(Config, UnknownNamesAreRefused) {
  LearnConfig c;
  EXPECT_NO_THROW(c.check());
  c.repeat_scope = "vision";
  EXPECT_THROW(c.check(), ParamError);
  c.repeat_scope = "state";
  c.boltzmann.schedule = "level";
  EXPECT_THROW(c.check(), ParamError);
  TrainSetup s = tinySetup(1, 1);
  s.train.learn.boltzmann.schedule = "nope";
  EXPECT_THROW(runLearn(s), ParamError);
}

TEST(Baseline, TargetRangeFromItsApparentWidth) {
  BaselineController b;
  vision::Detection d;
  d.visible = true;
  d.image_width = 160;
  d.image_height = 120;
  // A 0.4 m target whose centre is 1 m from the camera subtends 2 asin(0.2) = 23.07 deg of 60 deg.
  const double w = 2.0 * std::asin(0.2) / (M_PI / 3.0);
  d.bbox = cv::Rect(40, 10, static_cast<int>(w * 160), 50);
  d.bbox_norm = cv::Rect2d(40.0 / 160, 10.0 / 120, w, 50.0 / 120);
  // Front sonar range: 1 m + 0.15 (camera ahead of the centre) - 0.2 (ring) - 0.2 (target radius).
  EXPECT_NEAR(b.targetSonarRange(d), 0.75, 1e-9);
  d.bbox.x = 0;  // cut by the image border: no estimate
  EXPECT_LT(b.targetSonarRange(d), 0.0);
  d.visible = false;
  EXPECT_LT(b.targetSonarRange(d), 0.0);
}
