// The deep learner's parts that need no libtorch: replay with multi-step returns and priorities, the
// observation encoder and its layout, the plain forward pass, the model file, the Controller.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <unistd.h>

#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/deep/model_file.h"
#include "yamabico_rl/learning/deep/observation_encoder.h"
#include "yamabico_rl/learning/deep/q_function.h"
#include "yamabico_rl/learning/deep/replay.h"
#include "yamabico_rl/learning/perception.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sonar/som_file.h"
#include "deep_test_support.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning::deep;
using namespace yamabico_rl::learning::deep::test_support;

// ---------------------------------------------------------------------------------------------
// Replay: multi-step targets

TEST(DeepReplay, MultiStepReturnsStopAtTheEpisodesEnd) {
  const int dim = 2, n = 3;
  const double g = 0.9;
  ReplayBuffer r(1, 100, dim, n, g);
  // an episode of 5 decisions with rewards 0, 0, 0, 0, 1, the last one terminal
  for (int t = 0; t < 5; ++t) {
    const std::vector<float> o = obsOf(static_cast<float>(t), dim);
    r.add(0, o.data(), t % 9, t == 4 ? 1.0f : 0.0f, t == 4 ? StepEnd::Terminal : StepEnd::None);
    // a slot becomes sampleable when n more decisions (or the end) followed it
    EXPECT_EQ(r.sampleable(), t == 4 ? 5 : std::max(0, t + 1 - n)) << "after decision " << t;
  }
  double ret, disc;
  int64_t next;
  r.transition(0, ret, disc, next);  // r0 + g r1 + g^2 r2, bootstrap g^3 from slot 3
  EXPECT_DOUBLE_EQ(ret, 0.0);
  EXPECT_DOUBLE_EQ(disc, g * g * g);
  EXPECT_EQ(next, 3);
  r.transition(2, ret, disc, next);  // r2 + g r3 + g^2 r4, terminal
  EXPECT_NEAR(ret, g * g, 1e-12);
  EXPECT_DOUBLE_EQ(disc, 0.0);
  EXPECT_EQ(next, -1);
  r.transition(4, ret, disc, next);  // the terminal decision itself
  EXPECT_DOUBLE_EQ(ret, 1.0);
  EXPECT_DOUBLE_EQ(disc, 0.0);
  r.transition(3, ret, disc, next);  // window shortened by the end
  EXPECT_NEAR(ret, g, 1e-12);
  EXPECT_DOUBLE_EQ(disc, 0.0);
}

TEST(DeepReplay, ACutShortEpisodeBootstrapsFromItsFinalObservation) {
  const int dim = 3, n = 4;
  const double g = 0.5;
  ReplayBuffer r(1, 100, dim, n, g);
  const std::vector<float> fin = obsOf(42.0f, dim);
  for (int t = 0; t < 3; ++t) {
    const std::vector<float> o = obsOf(static_cast<float>(t), dim);
    r.add(0, o.data(), 1, 0.25f, t == 2 ? StepEnd::Truncated : StepEnd::None, t == 2 ? fin.data() : nullptr);
  }
  EXPECT_EQ(r.sampleable(), 3) << "the final observation is not a decision";
  double ret, disc;
  int64_t next;
  r.transition(0, ret, disc, next);
  EXPECT_NEAR(ret, 0.25 * (1 + g + g * g), 1e-7);
  EXPECT_NEAR(disc, g * g * g, 1e-12);
  EXPECT_EQ(next, 3);
  std::mt19937_64 rng(3);
  ReplayBatch b;
  r.sample(32, rng, 0.4, b);
  for (int i = 0; i < b.size; ++i) {
    if (b.index[static_cast<size_t>(i)] == 0) {
      EXPECT_EQ(b.next_obs[static_cast<size_t>(i) * dim], 42.0f);
    }
    EXPECT_NE(b.index[static_cast<size_t>(i)], 3) << "sampled the final observation as a decision";
  }
  // the next episode starts a fresh window: its slots do not reach back
  const std::vector<float> o = obsOf(7.0f, dim);
  r.add(0, o.data(), 2, 0.0f, StepEnd::None);
  EXPECT_EQ(r.sampleable(), 3);
}

TEST(DeepReplay, EnvironmentsKeepTheirOwnWindows) {
  ReplayBuffer r(2, 40, 1, 2, 1.0);
  for (int t = 0; t < 4; ++t) {
    for (int e = 0; e < 2; ++e) {
      const float v = static_cast<float>(10 * e + t);
      r.add(e, &v, e, static_cast<float>(e + 1), StepEnd::None);
    }
  }
  double ret, disc;
  int64_t next;
  r.transition(0, ret, disc, next);  // env 0, slot 0: rewards 1 + 1, next is env 0's slot 2
  EXPECT_DOUBLE_EQ(ret, 2.0);
  EXPECT_EQ(next, 2);
  r.transition(20, ret, disc, next);  // env 1 starts at slot 20: rewards 2 + 2
  EXPECT_DOUBLE_EQ(ret, 4.0);
  EXPECT_EQ(next, 22);
}

TEST(DeepReplay, OverwrittenSlotsAreNotSampled) {
  ReplayBuffer r(1, 10, 1, 1, 0.9);
  for (int t = 0; t < 25; ++t) {
    const float v = static_cast<float>(t);
    r.add(0, &v, 0, 0.0f, t % 5 == 4 ? StepEnd::Terminal : StepEnd::None);
  }
  EXPECT_LE(r.sampleable(), 10);
  std::mt19937_64 rng(1);
  ReplayBatch b;
  r.sample(200, rng, 0.4, b);
  for (int i = 0; i < b.size; ++i) EXPECT_GE(b.obs[static_cast<size_t>(i)], 15.0f) << "an overwritten decision";
}

TEST(DeepReplay, PrioritiesShiftTheSamplingAndWeightIt) {
  ReplayBuffer r(1, 100, 1, 1, 0.9, /*alpha=*/1.0, /*eps=*/0.0);
  for (int t = 0; t < 10; ++t) {
    const float v = static_cast<float>(t);
    r.add(0, &v, 0, 0.0f, t == 9 ? StepEnd::Terminal : StepEnd::None);
  }
  // slot 3 gets 9 times the priority of each other slot: half of the mass
  std::vector<int64_t> idx;
  std::vector<float> td;
  for (int t = 0; t < 10; ++t) {
    idx.push_back(t);
    td.push_back(t == 3 ? 9.0f : 1.0f);
  }
  r.updatePriorities(idx, td);
  std::mt19937_64 rng(5);
  ReplayBatch b;
  int hits = 0;
  const int rounds = 200;
  for (int k = 0; k < rounds; ++k) {
    r.sample(18, rng, 1.0, b);
    for (int i = 0; i < b.size; ++i) {
      if (b.index[static_cast<size_t>(i)] == 3) {
        ++hits;
        EXPECT_NEAR(b.weight[static_cast<size_t>(i)], 1.0f / 9.0f, 1e-5) << "importance weight of the heavy slot";
      } else {
        EXPECT_NEAR(b.weight[static_cast<size_t>(i)], 1.0f, 1e-5);
      }
    }
  }
  EXPECT_NEAR(hits / (18.0 * rounds), 0.5, 0.02);
  // uniform replay ignores priorities
  ReplayBuffer u(1, 100, 1, 1, 0.9);
  for (int t = 0; t < 10; ++t) {
    const float v = static_cast<float>(t);
    u.add(0, &v, 0, 0.0f, StepEnd::None);
  }
  u.updatePriorities({0}, {100.0f});
  u.sample(10, rng, 1.0, b);
  for (float w : b.weight) EXPECT_EQ(w, 1.0f);
}

TEST(DeepReplay, SamplingIsDeterministicForItsRng) {
  auto fill = [](ReplayBuffer& r) {
    for (int t = 0; t < 50; ++t) {
      const float v = static_cast<float>(t);
      r.add(t % 2, &v, t % 9, (t % 7) == 0 ? 1.0f : 0.0f, t % 11 == 10 ? StepEnd::Terminal : StepEnd::None);
    }
  };
  ReplayBuffer a(2, 100, 1, 3, 0.9), b(2, 100, 1, 3, 0.9);
  fill(a);
  fill(b);
  std::mt19937_64 ra(9), rb(9);
  ReplayBatch x, y;
  a.sample(64, ra, 0.4, x);
  b.sample(64, rb, 0.4, y);
  EXPECT_EQ(x.index, y.index);
  EXPECT_EQ(x.ret, y.ret);
}

// ---------------------------------------------------------------------------------------------
// The observation encoder

TEST(DeepEncoder, LayoutNamesAndStacksTheHistory) {
  ObservationConfig c;
  c.history = "1,3";
  c.memory = false;
  ObservationEncoder enc(c, 2.5, 300);
  EXPECT_EQ(enc.size(), 3 * (7 + 9 + 9));
  EXPECT_EQ(enc.layout().names[0], "sonar_0@t");
  EXPECT_EQ(enc.layout().names[7 + 1], "target_cx@t");
  EXPECT_EQ(enc.layout().names[7 + 9 + 8], "action_Fw/Fw@t");
  EXPECT_EQ(enc.layout().names[25], "sonar_0@t-1");
  EXPECT_EQ(enc.layout().names[50], "sonar_0@t-3");

  std::vector<float> out(static_cast<size_t>(enc.size()));
  double ranges[7];
  SensorFrame f;
  f.front_ranges = ranges;
  // frames whose sonar 0 reads 0.1 t [m]; the first one stands in for those before the start
  for (int t = 0; t < 5; ++t) {
    for (double& r : ranges) r = 0.1 * (t + 1);
    enc.observe(f, t == 0 ? -1 : t % 9, out.data());
    EXPECT_NEAR(out[0], 0.1 * (t + 1) / 2.5, 1e-6);
    EXPECT_NEAR(out[25], 0.1 * (std::max(0, t - 1) + 1) / 2.5, 1e-6) << "t-1 at " << t;
    EXPECT_NEAR(out[50], 0.1 * (std::max(0, t - 3) + 1) / 2.5, 1e-6) << "t-3 at " << t;
    for (int a = 0; a < 9; ++a) EXPECT_EQ(out[static_cast<size_t>(7 + 9 + a)], (t > 0 && a == t % 9) ? 1.0f : 0.0f);
  }
  enc.reset();
  for (double& r : ranges) r = 2.0;
  enc.observe(f, -1, out.data());
  EXPECT_NEAR(out[50], 2.0 / 2.5, 1e-6) << "the history is forgotten at reset";
}

TEST(DeepEncoder, TargetMeasuresAndLostSide) {
  ObservationConfig c;
  c.history = "";
  c.sonar = false;
  c.actions = false;
  c.memory = true;
  ObservationEncoder enc(c, 2.5, 300);
  ASSERT_EQ(enc.size(), 9 + 4);
  std::vector<float> out(static_cast<size_t>(enc.size()));
  SensorFrame f;
  f.detection.visible = true;
  f.detection.cx_norm = 0.75;
  f.detection.cy_norm = 0.5;
  f.detection.bbox_norm = cv::Rect2d(0.7, 0.3, 0.1, 0.4);
  f.detection.area_norm = 0.03;
  f.detection.size_measure = 0.4;
  f.vision_state = 7;
  enc.observe(f, -1, out.data());
  EXPECT_EQ(out[0], 1.0f);
  EXPECT_NEAR(out[1], 0.5f, 1e-6);  // 2 * 0.75 - 1
  EXPECT_NEAR(out[3], 0.1f, 1e-6);
  EXPECT_NEAR(out[6], 0.4f, 1e-6);
  EXPECT_EQ(out[7] + out[8], 0.0f);
  EXPECT_NEAR(out[9], 0.5f, 1e-6) << "memory: last seen centre";
  EXPECT_EQ(out[11], 0.0f) << "memory: seen just now";
  f.detection = vision::Detection();
  f.vision_state = vision::kStateLostRight;
  for (int k = 0; k < 30; ++k) enc.observe(f, 4, out.data());
  EXPECT_EQ(out[0], 0.0f);
  EXPECT_EQ(out[1], 0.0f) << "unseen: centre at 0";
  EXPECT_EQ(out[8], 1.0f) << "lost right";
  EXPECT_NEAR(out[9], 0.5f, 1e-6) << "memory keeps where it was seen";
  EXPECT_NEAR(out[11], 30.0f / 60.0f, 1e-6);
  EXPECT_EQ(out[12], 1.0f);
}

TEST(DeepEncoder, NonFiniteAndOutOfRangeReadingsAreHandledAndCounted) {
  ObservationConfig c;
  c.history = "";
  ObservationEncoder enc(c, 2.5, 300);
  std::vector<float> out(static_cast<size_t>(enc.size()));
  const double ranges[7] = {NAN, INFINITY, -INFINITY, -0.3, 7.0, 1.25, 0.0};
  SensorFrame f;
  f.front_ranges = ranges;
  enc.observe(f, -1, out.data());
  EXPECT_EQ(out[0], 1.0f) << "NaN reads as no echo";
  EXPECT_EQ(out[1], 1.0f) << "+inf reads as no echo";
  EXPECT_EQ(out[2], 0.0f) << "-inf reads as the minimum";
  EXPECT_EQ(out[3], 0.0f);
  EXPECT_EQ(out[4], 1.0f) << "clipped at the max range";
  EXPECT_NEAR(out[5], 0.5f, 1e-6);
  for (float v : out) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(enc.badRanges(), 4);
}

TEST(DeepEncoder, TheImageIsShrunkAndAMissingOneCounted) {
  ObservationConfig c;
  c.history = "";
  c.sonar = false;
  c.target = false;
  c.actions = false;
  c.memory = false;
  c.image = true;
  c.image_width = 4;
  c.image_height = 2;
  ObservationEncoder enc(c, 2.5, 300);
  ASSERT_EQ(enc.size(), 3 * 8);
  EXPECT_EQ(enc.layout().names[0], "image_b_r0_c0");
  EXPECT_EQ(enc.layout().names[23], "image_r_r1_c3");
  cv::Mat img(20, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  img(cv::Rect(30, 10, 10, 10)).setTo(cv::Scalar(255, 0, 51));  // bottom right quarter-cell block
  std::vector<float> out(static_cast<size_t>(enc.size()));
  SensorFrame f;
  f.image = &img;
  enc.observe(f, -1, out.data());
  EXPECT_NEAR(out[7], 1.0f, 1e-6) << "blue of the bottom-right cell";
  EXPECT_NEAR(out[16 + 7], 0.2f, 1e-6) << "red of the bottom-right cell";
  EXPECT_EQ(out[0], 0.0f);
  f.image = nullptr;
  enc.observe(f, -1, out.data());
  EXPECT_EQ(enc.missingImages(), 1);
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

TEST(DeepEncoder, ConfigErrorsNameTheKey) {
  ObservationConfig c;
  c.history = "3,1";
  EXPECT_THROW(c.check(), ParamError);
  c.history = "1,,2";
  EXPECT_THROW(c.check(), ParamError);
  c.history = "1,x";
  try {
    c.check();
    FAIL() << "accepted a malformed history";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("observation/history"), std::string::npos) << e.what();
  }
  c.history = "";
  EXPECT_NO_THROW(c.check());
}

// ---------------------------------------------------------------------------------------------
// The forward pass

TEST(DeepQFunction, ComputesTheLayersAndTheDuelingHead) {
  MlpParams p;
  DenseLayer h;
  h.in = 2;
  h.out = 2;
  h.w = {1, -1, 0.5, 0.5};
  h.b = {0, -1};
  p.hidden.push_back(h);
  p.head.in = 2;
  p.head.out = 9;
  p.head.w.assign(18, 0.0f);
  p.head.b.assign(9, 0.0f);
  for (int a = 0; a < 9; ++a) {
    p.head.w[static_cast<size_t>(2 * a)] = static_cast<float>(a);
    p.head.w[static_cast<size_t>(2 * a + 1)] = 1.0f;
  }
  QFunction q(p);
  const float x[2] = {3, 1};  // hidden: relu(3 - 1) = 2, relu(1.5 + 0.5 - 1) = 1
  float v[9];
  q.values(x, v);
  for (int a = 0; a < 9; ++a) EXPECT_FLOAT_EQ(v[a], 2.0f * a + 1.0f);
  EXPECT_EQ(q.greedy(x, 0x1FF), 8);
  EXPECT_EQ(q.greedy(x, 0x0FF), 7) << "masked action chosen";
  p.dueling = true;
  p.value.in = 2;
  p.value.out = 1;
  p.value.w = {0, 0};
  p.value.b = {10};
  q.setParams(p);
  q.values(x, v);
  for (int a = 0; a < 9; ++a) EXPECT_FLOAT_EQ(v[a], 10.0f + (2.0f * a + 1.0f) - 9.0f);  // mean of 2a+1 is 9
  const float ties[9] = {1, 3, 3, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(maskedArgmax(ties, 9, 0x1FF), 1);
  EXPECT_EQ(maskedArgmax(ties, 9, 0x1FD), 2);
}

// ---------------------------------------------------------------------------------------------
// The model file

TEST(DeepModelFile, RoundTripsExactly) {
  DeepSetup s = defaultSetup();
  s.deep.network.dueling = true;
  s.deep.network.hidden = "32,16";
  const DeepModel m = modelFor(s, 7);
  const std::string bytes = encodeModel(m);
  const DeepModel back = decodeModel(bytes, "mem");
  EXPECT_EQ(back.layout, m.layout);
  EXPECT_EQ(back.config_yaml, m.config_yaml);
  ASSERT_EQ(back.net.hidden.size(), 2u);
  EXPECT_EQ(back.net.hidden[1].w, m.net.hidden[1].w);
  EXPECT_EQ(back.net.head.b, m.net.head.b);
  EXPECT_EQ(back.net.value.w, m.net.value.w);
  EXPECT_EQ(encodeModel(back), bytes) << "the same model writes the same bytes";
  // through a policy directory, found by its kind
  const std::string dir = tempDir();
  DeepPolicy(m, testMap()).save(dir, "", "{\"episodes\": 3}");
  EXPECT_EQ(learning::policyKindOf(dir), "deep");
  const learning::LoadedPolicy loaded = learning::loadPolicy(dir);
  const auto* p = dynamic_cast<const DeepPolicy*>(loaded.policy.get());
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->model().net.head.w, m.net.head.w);
  EXPECT_EQ(p->setup().deep.network.hidden, "32,16");
  EXPECT_EQ(loaded.config_yaml, m.config_yaml);
  EXPECT_NE(loaded.summary_json.find("\"episodes\""), std::string::npos);
  EXPECT_EQ(learning::policyMapFile(dir), dir + "/" + learning::mapFileName(sonar::somMapToString(testMap())));
  std::vector<float> x(static_cast<size_t>(m.layout.size()), 0.3f);
  QFunction a(m.net), b(p->model().net);
  float qa[9], qb[9];
  a.values(x.data(), qa);
  b.values(x.data(), qb);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(qa[k], qb[k]);
}

TEST(DeepModelFile, TruncatedOrCorruptFilesAreRefusedWhole) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  const std::string bytes = encodeModel(modelFor(s, 3));
  // every cut, coarse through the file and fine at its end
  std::vector<size_t> cuts = {0, 1, 10, bytes.size() / 3, bytes.size() / 2, bytes.size() - 20};
  for (size_t k = 1; k <= 20; ++k) cuts.push_back(bytes.size() - k);
  for (size_t cut : cuts) {
    try {
      decodeModel(bytes.substr(0, cut), "cut.ydqn");
      FAIL() << "accepted the file cut at " << cut << " of " << bytes.size();
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.ydqn"), std::string::npos);
    }
  }
  // a flipped byte anywhere
  for (size_t at : {size_t(5), bytes.size() / 4, bytes.size() / 2, bytes.size() - 30}) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    try {
      decodeModel(bad, "flip.ydqn");
      FAIL() << "accepted a flipped byte at " << at;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("flip.ydqn"), std::string::npos);
    }
  }
  // a NaN weight with a valid checksum (written by a broken trainer) is refused too
  DeepModel m = modelFor(s, 3);
  m.net.hidden[0].w[5] = NAN;
  std::string nan_bytes;
  EXPECT_NO_THROW(nan_bytes = encodeModel(m));
  try {
    decodeModel(nan_bytes, "nan.ydqn");
    FAIL() << "accepted a NaN weight";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  // a missing file, and a directory without a model
  EXPECT_THROW(loadModel("/nonexistent/model.ydqn"), ModelError);
  EXPECT_THROW(loadDeepPolicy(tempDir()), learning::PolicyError);
}

TEST(DeepModelFile, AModelOfAnotherLayoutIsRefused) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  s.deep.observation.memory = false;  // the frames alone: one frame fewer is the layout's end
  s.deep.observation.history = "1,2,3";
  const DeepModel m = modelFor(s, 4);
  DeepSetup other = s;
  other.deep.observation.history = "1,2";  // one frame fewer
  const DeepPerception p(other.sim, other.tracker, other.deep.observation, 300);
  try {
    checkLayout(m.layout, p.layout(), "policy/model.ydqn");
    FAIL() << "accepted another layout";
  } catch (const ModelError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("another observation layout"), std::string::npos) << w;
    EXPECT_NE(w.find("inputs"), std::string::npos) << w;
  }
  // the same names but another normalisation (another sonar range)
  DeepSetup range = s;
  range.sim.sonar.max_range = 3.0;
  const DeepPerception pr(range.sim, range.tracker, range.deep.observation, 300);
  try {
    checkLayout(m.layout, pr.layout(), "policy/model.ydqn");
    FAIL() << "accepted another normalisation";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("sonar_0@t"), std::string::npos) << e.what();
  }
  // a model whose saved layout no longer matches its own configuration is refused by the loader
  DeepModel stale = m;
  stale.layout.names[3] = "sonar_3@then";
  EXPECT_THROW(DeepPolicy(stale, testMap()), ModelError);
  // and the controller refuses a model of another layout
  DeepModel small = modelFor(other, 1);
  EXPECT_THROW(DeepController(small, s), ModelError);
}

// ---------------------------------------------------------------------------------------------
// The Controller in learning::runEpisode decides as the deep environment's own loop

TEST(DeepController, RunEpisodeAgreesWithTheDeepLoop) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "32";
  const DeepModel m = modelFor(s, 11);
  sonar::KohonenMap map(4, 2, sonar::Topology::kRectangular, 7, 2.5);
  map.setWeights(Eigen::MatrixXd::Random(8, 7).cwiseAbs());
  learning::Perception perception(s.tracker, sonar::SonarQuantizer(map, sonar::QuantizerConfig()));
  sim::World world(s.sim);
  DeepController controller(m, s);
  learning::LearnConfig decide;
  decide.repeat_until_change = false;
  DeepEnv env(s.sim, s.tracker, s.deep);
  QFunction q(m.net);
  sim::ScenarioGenerator gen(s.sim, 17);
  for (int i = 0; i < 6; ++i) {
    const sim::Scenario sc = gen.next();
    std::mt19937_64 rng(1);
    const learning::EpisodeResult a = learning::runEpisode(world, perception, sc, controller, rng, decide);
    const learning::EpisodeResult b = runGreedyEpisode(env, q, s.deep.dqn.actionMask(), sc);
    EXPECT_EQ(a.outcome, b.outcome) << "scenario " << i;
    EXPECT_EQ(a.steps, b.steps) << "scenario " << i;
    EXPECT_DOUBLE_EQ(a.path_length, b.path_length) << "scenario " << i;
  }
}
