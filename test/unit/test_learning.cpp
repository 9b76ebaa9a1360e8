// Q-learning core: state space, update rule, greedy, Boltzmann, policy files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sys/stat.h>

#include "yamabico_rl/learning/boltzmann.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning;

TEST(StateSpace, PaperSizeAndRoundTrips) {
  StateSpace sp(11, 224);
  EXPECT_EQ(sp.size(), 2464);
  for (int s = 0; s < sp.size(); ++s) {
    int v, so;
    sp.split(s, v, so);
    EXPECT_EQ(sp.index(v, so), s);
  }
  EXPECT_EQ(sp.index(10, 223), 2463);
  EXPECT_THROW(sp.index(11, 0), std::out_of_range);
  EXPECT_THROW(sp.index(0, 224), std::out_of_range);
  int v, so;
  EXPECT_THROW(sp.split(2464, v, so), std::out_of_range);
}

TEST(Actions, NineWheelLevelPairsRoundTrip) {
  for (int a = 0; a < kNumActions; ++a) EXPECT_EQ(actionIndex(actionLevels(a)), a);
  EXPECT_EQ(actionIndex({1, 1}), 8);
  EXPECT_STREQ(actionName(8), "Fw/Fw");
  EXPECT_STREQ(actionName(0), "Bw/Bw");
  EXPECT_STREQ(actionName(5), "St/Fw");
  EXPECT_THROW(actionLevels(9), std::out_of_range);
  EXPECT_THROW(actionIndex({2, 0}), std::invalid_argument);
}

TEST(QTable, UpdateRuleOnHandComputedExamples) {
  QTable q(3, 9);
  q.set(1, 4, 0.5);
  q.set(1, 2, 0.8);  // max Q(s'=1) = 0.8
  // Q(0,3) = (1 - 0.1) * 0 + 0.1 * (0 + 0.9 * 0.8) = 0.072
  EXPECT_NEAR(q.update(0, 3, 0.0, 1, false, 0.1, 0.9), 0.072, 1e-12);
  // again: 0.9 * 0.072 + 0.1 * 0.72 = 0.1368
  EXPECT_NEAR(q.update(0, 3, 0.0, 1, false, 0.1, 0.9), 0.1368, 1e-12);
  // terminal: the next state's value is not used; reward 1, alpha 0.5: 0.5 * 0.5 + 0.5 * 1 = 0.75
  EXPECT_NEAR(q.update(1, 4, 1.0, 1, true, 0.5, 0.9), 0.75, 1e-12);
  // alpha 1 replaces the value
  EXPECT_NEAR(q.update(2, 0, 0.0, 1, false, 1.0, 0.5), 0.5 * 0.8, 1e-12);
  EXPECT_EQ(q.touched(), 4);
}

TEST(QTable, GreedyPicksTheMaximumAndBreaksTiesUniformly) {
  QTable q(2, 9);
  q.set(0, 6, 0.3);
  EXPECT_EQ(q.greedy(0), 6);
  std::mt19937_64 rng(3);
  EXPECT_EQ(q.greedy(0, &rng), 6);
  EXPECT_EQ(q.greedy(1), 0);  // all equal: lowest index without an rng
  int counts[9] = {0};
  for (int i = 0; i < 9000; ++i) ++counts[q.greedy(1, &rng)];
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
}

TEST(QTable, AMaskTakesActionsOutOfTheMaximumAndTheGreedyChoice) {
  QTable q(2, 9);
  q.set(0, 0, 0.9);  // the best value, but masked out below
  q.set(0, 3, 0.7);  // masked out too
  q.set(0, 5, 0.4);
  q.set(1, 0, 0.5);  // state 1: only masked actions are non-zero
  EXPECT_TRUE(q.allAllowed());
  EXPECT_DOUBLE_EQ(q.maxQ(0), 0.9);
  q.setAllowed(0x1FFu & ~((1u << 0) | (1u << 1) | (1u << 3)));
  EXPECT_FALSE(q.allAllowed());
  EXPECT_FALSE(q.allowed(0));
  EXPECT_TRUE(q.allowed(2));
  EXPECT_DOUBLE_EQ(q.maxQ(0), 0.4);
  EXPECT_EQ(q.greedy(0), 5);
  EXPECT_DOUBLE_EQ(q.maxQ(1), 0.0);
  EXPECT_EQ(q.greedy(1), 2);  // lowest allowed index among the ties
  std::mt19937_64 rng(4);
  int counts[9] = {0};
  for (int i = 0; i < 6000; ++i) ++counts[q.greedy(1, &rng)];
  for (int a : {0, 1, 3}) EXPECT_EQ(counts[a], 0);
  for (int a : {2, 4, 5, 6, 7, 8}) EXPECT_NEAR(counts[a], 1000, 150);
  // the update bootstraps from the allowed maximum: 0.5 * (0 + 0.9 * 0.4)
  EXPECT_NEAR(q.update(1, 8, 0.0, 0, false, 0.5, 0.9), 0.18, 1e-12);
  EXPECT_THROW(q.setAllowed(0), std::invalid_argument);
  EXPECT_THROW(q.setAllowed(1u << 9), std::invalid_argument);  // no action of the table
}

TEST(Boltzmann, ProbabilitiesAreTheSoftmaxAndStableAtExtremes) {
  const double q[3] = {1.0, 2.0, 3.0};
  double p[3];
  boltzmannProbabilities(q, 3, 1.0, p);
  const double z = std::exp(1.0) + std::exp(2.0) + std::exp(3.0);
  EXPECT_NEAR(p[0], std::exp(1.0) / z, 1e-12);
  EXPECT_NEAR(p[2], std::exp(3.0) / z, 1e-12);
  // Huge values and tiny temperatures: no overflow, no NaN; tends to greedy.
  const double big[3] = {1e300, 1e300 - 1e290, -1e300};
  boltzmannProbabilities(big, 3, 1e-300, p);
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_DOUBLE_EQ(p[2], 0.0);
  boltzmannProbabilities(q, 3, 1e6, p);  // very hot: uniform
  EXPECT_NEAR(p[0], 1.0 / 3, 1e-5);
}

TEST(Boltzmann, SampleFrequenciesMatchTheSoftmax) {
  const double q[9] = {0.1, 0.5, 0.2, 0.0, 0.9, 0.3, 0.3, 0.7, 0.05};
  const double t = 0.2;
  double p[9];
  boltzmannProbabilities(q, 9, t, p);
  std::mt19937_64 rng(42);
  const int n = 200000;
  int counts[9] = {0};
  for (int i = 0; i < n; ++i) ++counts[boltzmannSample(q, 9, t, rng)];
  for (int a = 0; a < 9; ++a) {
    const double sd = std::sqrt(n * p[a] * (1 - p[a]));
    EXPECT_NEAR(counts[a], n * p[a], 5 * sd + 1) << "action " << a;  // 5 sigma
  }
  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(boltzmannSample(q, 9, t, a), boltzmannSample(q, 9, t, b));
}

TEST(Boltzmann, ScheduleAndSpreadScaling) {
  BoltzmannConfig c;
  c.t_start = 1.0;
  c.t_decay = 0.5;
  c.t_min = 0.1;
  EXPECT_DOUBLE_EQ(scheduledTemperature(c, 0), 1.0);
  EXPECT_DOUBLE_EQ(scheduledTemperature(c, 2), 0.25);
  EXPECT_DOUBLE_EQ(scheduledTemperature(c, 50), 0.1);
  const double q[3] = {0.2, 0.6, 0.4};
  EXPECT_DOUBLE_EQ(effectiveTemperature(c, 0.5, q, 3), 0.5);
  c.spread_scaled = true;
  c.t_floor = 0.01;
  EXPECT_NEAR(effectiveTemperature(c, 0.5, q, 3), 0.5 * 0.4 + 0.01, 1e-12);
}

namespace {
std::string tempDir() {
  char name[] = "/tmp/yamabico_policy_XXXXXX";
  return mkdtemp(name);
}
std::string readText(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
/** The PolicyError message of loading @p dir, "" when it loads. */
std::string refusal(const std::string& dir, const PolicyExpectation& expect) {
  try {
    loadPolicy(dir, expect);
  } catch (const PolicyError& e) {
    return e.what();
  }
  return "";
}
sonar::KohonenMap smallMap() {
  sonar::KohonenMap m(4, 2, sonar::Topology::kRectangular, 7, 2.5);
  Eigen::MatrixXd w = Eigen::MatrixXd::Random(8, 7).cwiseAbs();
  m.setWeights(w);
  return m;
}
}  // namespace

TEST(Policy, SaveLoadRoundTripsExactly) {
  const std::string dir = tempDir();
  const sonar::KohonenMap map = smallMap();
  QTable q(11 * (8 + 128), 9);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& v : q.values()) v = u(rng) / 3.0;
  saveTable(dir, q, map, 11, "train: {}\n", "{}\n");
  const TableFiles p = loadTable(dir, {11, 8 + 128});
  EXPECT_TRUE(p.q == q);
  EXPECT_EQ(p.map.nodeCount(), 8);
  EXPECT_EQ(p.map.weights(), map.weights());
  EXPECT_EQ(p.config_yaml, "train: {}\n");
  // Saving again with another map leaves exactly one map file, the one the table names.
  saveTable(dir, q, smallMap(), 11, "", "");
  EXPECT_NO_THROW(loadTable(dir));
}

// The table names the hash of the config.yaml saved with it. While a save changes the config, the
// previous one is kept as config.prev.yaml until its table is committed, so a save killed in between
// leaves the previous table loadable with its own config; a config.yaml edited or replaced otherwise
// is refused. A version-1 table (no hash) loads with config.prev.yaml when one is there, else with
// config.yaml. The table's bytes depend on the values, the map and the config only.
TEST(Policy, TheTableNamesItsConfig) {
  const std::string dir = tempDir();
  const std::string a = "learning: {reverse_actions: false}\n", b = "learning: {reverse_actions: true}\n";
  QTable q(11 * 136, 9);
  q.set(5, 2, 0.25);
  const sonar::KohonenMap map = smallMap();
  saveTable(dir, q, map, 11, a, "{\"wall_s\": 1.5}\n");
  const std::string table = readText(dir + "/q_table.txt");
  saveTable(dir, q, map, 11, a, "{\"wall_s\": 2.5}\n");  // another run's timings: the same table
  EXPECT_EQ(readText(dir + "/q_table.txt"), table);
  TableFiles p = loadTable(dir, {11, 136});
  EXPECT_EQ(p.config_yaml, a);
  EXPECT_EQ(p.summary_json, "{\"wall_s\": 2.5,\n  \"q_table\": \"" + contentHash(table) + "\"}\n");
  EXPECT_FALSE(p.summary_stale);
  EXPECT_FALSE(std::ifstream(dir + "/config.prev.yaml").good()) << "kept after its table was committed";

  // A save of config b killed after its config.yaml, before its table: the previous pair loads.
  std::ofstream(dir + "/config.prev.yaml") << a;
  std::ofstream(dir + "/config.yaml") << b;
  p = loadTable(dir, {11, 136});
  EXPECT_TRUE(p.q == q);
  EXPECT_EQ(p.config_yaml, a);
  // Without the previous config (edited, replaced), the table is refused.
  std::remove((dir + "/config.prev.yaml").c_str());
  std::string why = refusal(dir, {11, 136});
  EXPECT_NE(why.find("is not the configuration"), std::string::npos) << "accepted another config: " << why;
  std::remove((dir + "/config.yaml").c_str());
  why = refusal(dir, {11, 136});
  EXPECT_NE(why.find("cannot read"), std::string::npos) << "accepted a table without its config: " << why;

  // The save of b completes: the table names b, and config.prev.yaml is gone.
  saveTable(dir, q, map, 11, a, "");
  saveTable(dir, q, map, 11, b, "");
  EXPECT_EQ(loadTable(dir, {11, 136}).config_yaml, b);
  EXPECT_FALSE(std::ifstream(dir + "/config.prev.yaml").good());

  // Version 1: the same table without the hash line.
  std::string text = readText(dir + "/q_table.txt");
  ASSERT_EQ(text.rfind("yamabico_q_table 2\n", 0), 0u) << text.substr(0, 40);
  text.replace(0, 18, "yamabico_q_table 1");
  text.erase(text.find("config "), text.find("values\n") - text.find("config "));
  std::ofstream(dir + "/q_table.txt") << text;
  p = loadTable(dir, {11, 136});
  EXPECT_TRUE(p.q == q);
  EXPECT_EQ(p.config_yaml, b);
  std::ofstream(dir + "/config.prev.yaml") << a;  // a version-2 save over it, killed before its table
  EXPECT_EQ(loadTable(dir, {11, 136}).config_yaml, a);

  // Saved without a config: a config.yaml left there belongs to no table and is not read.
  saveTable(dir, q, map, 11, "", "");
  EXPECT_EQ(loadTable(dir, {11, 136}).config_yaml, "");
}

// summary.json names the hash of the table it was saved with. A save killed after its summary and
// before its table leaves the previous table with the new summary: that summary is not given as the
// table's (summary_stale). A summary that names no table (older policies) is given as it is.
TEST(Policy, TheSummaryNamesItsTable) {
  const std::string dir = tempDir();
  QTable q(11 * 136, 9), r(11 * 136, 9);
  r.set(7, 1, 0.5);
  const sonar::KohonenMap map = smallMap();
  saveTable(dir, q, map, 11, "", "{\"run\": 1}\n");
  const std::string table = readText(dir + "/q_table.txt");
  EXPECT_EQ(summaryTableHash(readText(dir + "/summary.json")), contentHash(table));
  TableFiles p = loadTable(dir, {11, 136});
  EXPECT_EQ(p.summary_json, withTableHash("{\"run\": 1}\n", contentHash(table)));
  EXPECT_FALSE(p.summary_stale);

  // The next save (another table) killed after its summary: the table stays, its summary is gone.
  saveTable(dir, r, map, 11, "", "{\"run\": 2}\n");
  const std::string next_summary = readText(dir + "/summary.json");
  std::ofstream(dir + "/q_table.txt") << table;
  p = loadTable(dir, {11, 136});
  EXPECT_TRUE(p.q == q);
  EXPECT_TRUE(p.summary_stale);
  EXPECT_EQ(p.summary_json, "");
  EXPECT_EQ(readText(dir + "/summary.json"), next_summary) << "the file itself is left alone";

  // A summary without the field (written before it existed) loads as it is.
  std::ofstream(dir + "/summary.json") << "{\"run\": 0}\n";
  p = loadTable(dir, {11, 136});
  EXPECT_FALSE(p.summary_stale);
  EXPECT_EQ(p.summary_json, "{\"run\": 0}\n");

  // The field's formatting: an empty object gets it alone; anything but an object is refused.
  EXPECT_EQ(withTableHash(" {}\n", "ab"), " {\"q_table\": \"ab\"}\n");
  EXPECT_EQ(withTableHash("{\n  \"a\": 1\n}\n", "ab"), "{\n  \"a\": 1,\n  \"q_table\": \"ab\"\n}\n");
  EXPECT_THROW(withTableHash("[1]", "ab"), PolicyError);
  EXPECT_THROW(withTableHash("", "ab"), PolicyError);
  EXPECT_THROW(withTableHash("{\"q_table\": \"cd\"}", "ab"), PolicyError);
  // A save with such a summary is refused before it writes anything.
  const std::string before = readText(dir + "/q_table.txt");
  EXPECT_THROW(saveTable(dir, r, map, 11, "b: 1\n", "[not an object]\n"), PolicyError);
  EXPECT_EQ(readText(dir + "/q_table.txt"), before);
  EXPECT_FALSE(std::ifstream(dir + "/config.yaml").good());
  EXPECT_EQ(readText(dir + "/summary.json"), "{\"run\": 0}\n");
}

// What killed saves leave ("<file>.tmp.XXXXXX" of the policy's own files) is removed by the next save;
// other files are not touched.
TEST(Policy, ASaveRemovesTheTemporariesOfKilledSaves) {
  const std::string dir = tempDir();
  const char* const leftovers[] = {"q_table.txt.tmp.a1B2c3", "config.yaml.tmp.XXXXXX", "summary.json.tmp.000000",
                                   "som_0123456789abcdef.map.tmp.zzzzzz", "learning_curve.csv.tmp.Ab12Cd",
                                   "config.prev.yaml.tmp.q1w2e3", "learning_curve.png.tmp.png"};
  const char* const kept[] = {"notes.txt", "q_table.txt.tmp.toolong", "mine.yaml.tmp.abcdef", "q_table.txt.bak"};
  for (const char* n : leftovers) std::ofstream(dir + "/" + n) << "x";
  for (const char* n : kept) std::ofstream(dir + "/" + n) << "x";
  saveTable(dir, QTable(11 * 136, 9), smallMap(), 11, "", "");
  for (const char* n : leftovers) EXPECT_FALSE(std::ifstream(dir + "/" + n).good()) << n;
  for (const char* n : kept) EXPECT_TRUE(std::ifstream(dir + "/" + n).good()) << n;
  EXPECT_NO_THROW(loadTable(dir, {11, 136}));
}

TEST(Policy, MismatchedOrCorruptPoliciesAreRefused) {
  const std::string dir = tempDir();
  QTable q(11 * 136, 9);
  saveTable(dir, q, smallMap(), 11, "", "");
  auto refused = [&](const std::string& what) {
    const std::string why = refusal(dir, {11, 136});
    EXPECT_NE(why.find(what), std::string::npos) << "expected '" << what << "', got: '" << why << "'";
  };
  const std::string why = refusal(dir, {11, 224});
  EXPECT_NE(why.find("136 sonar states"), std::string::npos) << "a policy of another state space: '" << why << "'";
  const std::string text = readText(dir + "/q_table.txt");
  std::ofstream(dir + "/q_table.txt") << text.substr(0, text.size() / 2);
  refused("truncated");
  std::string bad = text;
  bad.replace(bad.find("values\n") + 7, 1, "nan");
  std::ofstream(dir + "/q_table.txt") << bad;
  refused("non-finite");
  std::ofstream(dir + "/q_table.txt") << "hello\n";
  refused("not a yamabico Q table");
  // A header that declares far more values than the file holds is refused before anything is allocated
  // (1000 x 1,000,000 x 9 doubles would be 72 GB).
  std::ofstream(dir + "/q_table.txt") << "yamabico_q_table 2\nvision_states 1000\nsonar_states 1000000\nactions 9\n"
                                          "map som_0.map\nconfig none\nvalues\n0 0 0\nend\n";
  const std::string huge = refusal(dir, {});
  EXPECT_NE(huge.find("declares 9000000000 values"), std::string::npos) << huge;
  std::ofstream(dir + "/q_table.txt") << text;
  EXPECT_NO_THROW(loadTable(dir, {11, 136}));
  const std::string map_name = text.substr(text.find("map ") + 4, text.find(".map") + 4 - text.find("map ") - 4);
  {
    std::ofstream f(dir + "/" + map_name, std::ios::app);
    f << "# tampered\n";
  }
  refused("does not match its hash");
  try {
    loadPolicy("/nonexistent/policy");
    ADD_FAILURE();
  } catch (const PolicyError& e) {
    EXPECT_NE(std::string(e.what()).find("./yamabico train"), std::string::npos) << e.what();
  }
}
