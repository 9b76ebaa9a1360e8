// rostest: learning through the lockstep graph (train_equivalence.test) produces the same Q table
// as learning::learn in this process, with the setup the nodes actually run (read back from their
// parameters), the same seed, the same episodes and the same map. Compared exactly.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "test_common.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/ros/policy_ros.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sonar/som_file.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

/** Reads the fields of `config` that a node has under `ns` (other parameters there are ignored). */
template <class Config>
void readFrom(const std::string& ns, Config& config) {
  ros_params::Reader reader{ros::NodeHandle(ns)};
  config.visit(reader);
}

}  // namespace

TEST(TrainEquivalence, LockstepGraphLearnsTheInProcessTable) {
  ros::NodeHandle pnh("~");
  std::string save_dir;
  ASSERT_TRUE(pnh.getParam("save_dir", save_dir));
  // The directory is written once, when the node is done (save_period 0).
  ASSERT_TRUE(waitFor([&] { return exists(save_dir + "/q_table.txt"); }, 200.0))
      << "q_policy wrote no table to " << save_dir;
  const learning::TableFiles graph = learning::loadTable(save_dir);

  learning::TrainSetup setup;
  readFrom("/yamabico_sim", setup.sim);
  readFrom("/target_tracker", setup.tracker);
  readFrom("/sonar_quantizer", setup.quantizer);
  readFrom("/q_policy", setup.train);
  setup.train.lem = false;  // q_policy.launch sets it for learn mode
  std::string map_file;
  ASSERT_TRUE(ros::param::get("/sonar_quantizer/map_file", map_file));
  const sonar::KohonenMap map = sonar::loadSomMap(map_file);
  EXPECT_EQ(sonar::somMapToString(map), sonar::somMapToString(graph.map)) << "the saved policy records another map";
  int sim_seed = 0;
  ASSERT_TRUE(ros::param::get("/yamabico_sim/seed", sim_seed));
  ASSERT_EQ(sim_seed, setup.train.seed) << "simulator and policy must share the seed";
  ASSERT_EQ(setup.sim.max_steps, 80);
  ASSERT_EQ(setup.train.max_episodes, 30);

  learning::QTable q(graph.q.states(), learning::kNumActions, setup.train.learn.initial_q);
  std::vector<learning::CurvePoint> curve;
  learning::TrainSummary summary;
  learning::learn(setup, map, q, curve, summary);
  ASSERT_EQ(summary.episodes, 30);
  int successes = 0;
  for (const auto& p : curve) successes += p.outcome == static_cast<int>(sim::Outcome::Success);

  ASSERT_EQ(q.states(), graph.q.states());
  long long differ = 0, first = -1;
  double max_diff = 0.0;
  for (size_t i = 0; i < q.values().size(); ++i) {
    const double d = std::abs(q.values()[i] - graph.q.values()[i]);
    if (d > 0) {
      ++differ;
      if (first < 0) first = static_cast<long long>(i);
    }
    max_diff = std::max(max_diff, d);
  }
  // the rule the launch file asked for is the one both learned with
  double expect_lambda = -1.0;
  bool expect_timeout = false, expect_reverse = true;
  ASSERT_TRUE(pnh.getParam("expect_lambda", expect_lambda));
  ASSERT_TRUE(pnh.getParam("expect_timeout_terminal", expect_timeout));
  ASSERT_TRUE(pnh.getParam("expect_reverse_actions", expect_reverse));
  EXPECT_EQ(setup.train.learn.lambda, expect_lambda);
  EXPECT_EQ(setup.train.learn.timeout_terminal, expect_timeout);
  EXPECT_EQ(setup.train.learn.reverse_actions, expect_reverse);
  std::printf("learning rule: lambda %g, timeout_terminal %d, reverse_actions %d\n", setup.train.learn.lambda,
              setup.train.learn.timeout_terminal, setup.train.learn.reverse_actions);
  std::printf("in-process: %lld entries touched, %d successes in %lld episodes; graph: %lld touched; %lld differ "
              "(max %.3g)\n", q.touched(), successes, summary.episodes, graph.q.touched(), differ, max_diff);
  EXPECT_GT(q.touched(), 100) << "the run should make many entries non-zero";
  EXPECT_EQ(differ, 0) << "first differing entry: state " << first / 9 << " action " << first % 9;
  EXPECT_EQ(max_diff, 0.0);

  // The node's summary agrees on the episodes and reports no ordering anomaly.
  const nlohmann::json sj = nlohmann::json::parse(graph.summary_json);
  EXPECT_EQ(sj.at("episodes").get<long long>(), 30);
  EXPECT_EQ(sj.at("successes").get<int>(), successes);
  EXPECT_EQ(sj.at("late_episode_events").get<long long>(), 0);
  if (!::testing::Test::HasFailure()) std::system(("rm -rf '" + save_dir + "'").c_str());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_equivalence");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
