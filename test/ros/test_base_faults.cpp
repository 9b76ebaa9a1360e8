// rostest (base_faults.test): faults injected by the emulator are counted by the driver and survived;
// the emulator's reset_random places the scenarios of its own seeded sequence.
#include <nav_msgs/Odometry.h>

#include "test_base_common.h"
#include "yamabico_rl/ResetRandom.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

TEST(BaseFaults, GarbageAndBadCrcsAreCountedAndSurvived) {
  test::BaseWatcher w;
  ros::NodeHandle nh;
  int odom = 0;
  ros::Subscriber sub = nh.subscribe<nav_msgs::Odometry>("odom", 100, [&](const nav_msgs::Odometry::ConstPtr&) { ++odom; });
  test::CommandSource source(10.0);
  ASSERT_TRUE(waitFor([&] { return w.connected() && w.emulator.seen; }, 15.0)) << w.driver.message;
  ASSERT_TRUE(w.freshDiagnostics());
  EXPECT_EQ(w.driver.num("bad crc"), 0.0);
  EXPECT_EQ(w.driver.num("garbage bytes"), 0.0);
  const double losses0 = w.driver.num("link losses");

  // Drive while the line is noisy.
  source.left = 1;
  source.right = -1;
  source.enabled = true;
  ASSERT_TRUE(w.call("/yamabico_base_emulator/set_faults", true));
  ASSERT_TRUE(waitFor([&] { return w.emulator.num("injected bad crc") >= 15 && w.emulator.num("injected garbage bytes") >= 100; },
                      20.0));
  EXPECT_TRUE(w.motorsAre(1, -1));  // commands went on reaching the motors
  ASSERT_TRUE(w.call("/yamabico_base_emulator/set_faults", false));

  // The driver counted exactly what was injected (garbage never holds a sync byte; the emulator
  // corrupts only CRCs), lost nothing else, and stayed connected throughout.
  ASSERT_TRUE(waitFor(
      [&] {
        // (a lost frame shows in "missed frames" when the next valid one arrives)
        return w.freshDiagnostics(1.0) && w.driver.num("bad crc") == w.emulator.num("injected bad crc") &&
               w.driver.num("garbage bytes") == w.emulator.num("injected garbage bytes") &&
               w.driver.num("missed frames") == w.emulator.num("injected bad crc");
      },
      5.0))
      << "driver bad crc " << w.driver.get("bad crc") << " vs injected " << w.emulator.get("injected bad crc")
      << "; driver garbage " << w.driver.get("garbage bytes") << " vs injected " << w.emulator.get("injected garbage bytes")
      << "; missed frames " << w.driver.get("missed frames");
  EXPECT_EQ(w.driver.num("truncated"), 0.0);
  EXPECT_EQ(w.driver.num("oversized"), 0.0);
  EXPECT_EQ(w.driver.num("link losses"), losses0);
  EXPECT_TRUE(w.connected());
  EXPECT_EQ(w.driver.level, diagnostic_msgs::DiagnosticStatus::OK) << w.driver.message;
  // The data keeps flowing.
  const int before = odom;
  ASSERT_TRUE(waitFor([&] { return odom >= before + 10; }, 2.0));
  EXPECT_TRUE(w.motorsAre(1, -1));
}

// reset_random without a seed: the next episode's own scenario, drawn from (seed, episode) as
// yamabico_sim and the trainer draw it, so two in a row are episodes e and e + 1 of that stream;
// with a seed, the scenario of that seed.
TEST(BaseFaults, ResetRandomPlacesTheSeededSequence) {
  sim::SimConfig sc;
  ros_params::Reader reader{ros::NodeHandle("/yamabico_base_emulator")};
  sc.visit(reader);
  auto drawn = [&](uint64_t seed) { return sim::ScenarioGenerator(sc, seed).next(); };
  ResetRandom first, second, seeded;
  first.request.seed = second.request.seed = -1;
  seeded.request.seed = 77;
  ASSERT_TRUE(ros::service::waitForService("/yamabico_base_emulator/reset_random", 10.0));
  ASSERT_TRUE(ros::service::call("/yamabico_base_emulator/reset_random", first));
  ASSERT_TRUE(ros::service::call("/yamabico_base_emulator/reset_random", second));
  ASSERT_TRUE(ros::service::call("/yamabico_base_emulator/reset_random", seeded));
  const sim::Scenario a = fromMsg(first.response.scenario), b = fromMsg(second.response.scenario);
  int found = -1;
  for (uint64_t e = 1; e <= 50 && found < 0; ++e) {
    const uint64_t base = static_cast<uint64_t>(sc.seed);
    if (a == drawn(streamSeed(base, e, kStreamScenario)) && b == drawn(streamSeed(base, e + 1, kStreamScenario))) {
      found = static_cast<int>(e);
    }
  }
  EXPECT_GT(found, 0) << "the two scenarios are not consecutive episodes of the seeded stream";
  EXPECT_TRUE(fromMsg(seeded.response.scenario) == drawn(77));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_base_faults");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
