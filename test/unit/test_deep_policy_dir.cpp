// The deep policy directory (bad files refused whole, with the file and the fault named; atomic saves) and
// the controller's handling of bad readings.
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
// The deep policy directory: bad files are refused whole, with the file and the fault named

namespace {
std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
void writeAll(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }
std::string modelPath(const std::string& dir) {
  std::istringstream in(readAll(dir + "/" + kDeepFile));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model ", 0) == 0) return dir + "/" + line.substr(6);
  }
  return "";
}
/** The message of the PolicyError loadPolicy(dir) throws ("" when it loads). */
std::string refusal(const std::string& dir) {
  try {
    learning::loadPolicy(dir);
  } catch (const learning::PolicyError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DeepPolicyDir, CorruptTruncatedOrForeignFilesAreRefusedWithTheirName) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  const DeepModel m = modelFor(s, 21);
  const std::string dir = tempDir();
  DeepPolicy(m, testMap()).save(dir, "", "{}");
  ASSERT_EQ(refusal(dir), "");
  const std::string model = modelPath(dir), bytes = readAll(model);
  ASSERT_FALSE(bytes.empty());
  // a truncated model
  writeAll(model, bytes.substr(0, bytes.size() - 7));
  std::string why = refusal(dir);
  EXPECT_NE(why.find(model), std::string::npos) << why;
  // a flipped byte
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x01);
  writeAll(model, flipped);
  why = refusal(dir);
  EXPECT_NE(why.find("corrupt"), std::string::npos) << why;
  // restored, it loads again
  writeAll(model, bytes);
  ASSERT_EQ(refusal(dir), "");
  // config.yaml edited: refused (the decision structure and the simulator are read from it)
  const std::string config = readAll(dir + "/config.yaml");
  writeAll(dir + "/config.yaml", config + "# edited\n");
  why = refusal(dir);
  EXPECT_NE(why.find("config.yaml"), std::string::npos) << why;
  writeAll(dir + "/config.yaml", config);
  // a commit file naming a missing model
  writeAll(dir + "/" + kDeepFile, "yamabico_deep_policy 1\nmap " + learning::mapFileName(sonar::somMapToString(testMap())) +
                                      "\nmodel model_0000000000000000.ydqn\nconfig " + learning::contentHash(config) + "\n");
  why = refusal(dir);
  EXPECT_NE(why.find("model_0000000000000000.ydqn"), std::string::npos) << why;
  // a commit file of another version
  writeAll(dir + "/" + kDeepFile, "yamabico_deep_policy 7\n");
  why = refusal(dir);
  EXPECT_NE(why.find("version 7"), std::string::npos) << why;
}

TEST(DeepPolicyDir, AModelOfAnotherLayoutIsRefusedByTheLoader) {
  // A model whose layout is not what its configuration's perception gives (another build of the encoder).
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  DeepModel m = modelFor(s, 22);
  DeepSetup other = s;
  other.deep.observation.history = "1";
  const DeepModel foreign = modelFor(other, 22);
  m.layout = foreign.layout;
  m.net = foreign.net;  // consistent in itself, but not the layout its configuration gives
  try {
    DeepPolicy p(m, testMap());
    FAIL() << "accepted a model of another layout";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("layout"), std::string::npos) << e.what();
  }
}

TEST(DeepPolicyDir, SavesAreAtomicAndReplaceTheModel) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  const std::string dir = tempDir();
  DeepPolicy(modelFor(s, 1), testMap()).save(dir, "", "{\"n\": 1}");
  const std::string first = modelPath(dir);
  DeepPolicy(modelFor(s, 2), testMap()).save(dir, "", "{\"n\": 2}");
  const std::string second = modelPath(dir);
  EXPECT_NE(first, second) << "the model is named by its content";
  EXPECT_FALSE(std::ifstream(first).good()) << "the previous model is removed once the new one is committed";
  const learning::LoadedPolicy p = learning::loadPolicy(dir);
  EXPECT_NE(p.summary_json.find("\"n\": 2"), std::string::npos);
  EXPECT_EQ(p.policy->kind(), "deep");
  EXPECT_FALSE(p.policy->learnsOnline());
  // the decision structure the recorded configuration gives evaluate and the node
  const learning::LearnConfig d = deepDecisionConfig(s.deep.dqn);
  EXPECT_FALSE(d.repeat_until_change);
  EXPECT_NO_THROW(p.policy->configure(d));
  learning::LearnConfig held = d;
  held.repeat_until_change = true;
  EXPECT_THROW(p.policy->configure(held), std::invalid_argument);
}

TEST(DeepController, BadRangesAreTakenAsNoEchoAndCounted) {
  DeepSetup s = defaultSetup();
  s.deep.network.hidden = "8";
  const DeepModel m = modelFor(s, 23);
  DeepController c(m, s);
  learning::Observation obs;
  obs.vision = 9;
  for (double& r : obs.front_ranges) r = 1.0;
  obs.front_ranges[2] = NAN;
  obs.front_ranges[4] = INFINITY;
  std::mt19937_64 rng(1);
  const int a = c.act(obs, rng);
  EXPECT_TRUE((s.deep.dqn.actionMask() >> a) & 1u);
  EXPECT_EQ(c.encoder().badRanges(), 2);
  double q[9];
  ASSERT_TRUE(c.lastValues(q));
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
}
