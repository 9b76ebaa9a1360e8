// rostest (base_policy.test): q_policy reaches the target through the serial link. The emulator
// places an easy scenario (the target ahead, no obstacle in the way) up to `attempts` times; the
// test passes on the first episode that ends in success.
#include <cstdio>

#include "test_base_common.h"
#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SetScenario.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

TEST(BasePolicy, ThePolicyReachesTheTargetThroughTheSerialLink) {
  ros::NodeHandle nh, pnh("~");
  int attempts = 3;
  double episode_timeout = 30.0;
  pnh.param("attempts", attempts, 3);
  pnh.param("episode_timeout", episode_timeout, 30.0);
  test::BaseWatcher w;
  std::vector<EpisodeEvent> events;
  ros::Subscriber sub = nh.subscribe<EpisodeEvent>("episode", 10, [&](const EpisodeEvent::ConstPtr& e) { events.push_back(*e); });
  ASSERT_TRUE(waitFor([&] { return w.connected(); }, 20.0)) << w.driver.message;
  ASSERT_TRUE(ros::service::waitForService("/yamabico_base_emulator/set_scenario", ros::Duration(10.0)));
  // The policy must be up and commanding (it answers states with wheel commands).
  ASSERT_TRUE(waitFor([&] { return w.driver.num("commands out") > 0 && w.motors_count > 1; }, 20.0));

  int successes = 0;
  for (int a = 0; a < attempts && successes == 0; ++a) {
    SetScenario srv;
    srv.request.scenario.robot.x = 1.0;
    srv.request.scenario.robot.y = 1.5;
    srv.request.scenario.robot.theta = 0.0;
    srv.request.scenario.target_x = 2.1;
    srv.request.scenario.target_y = 1.5;
    srv.request.scenario.obstacle_shape = "cylinder";  // out of the way, behind the robot
    srv.request.scenario.obstacle_x = 0.4;
    srv.request.scenario.obstacle_y = 2.6;
    srv.request.scenario.obstacle_width = srv.request.scenario.obstacle_height = 0.3;
    ASSERT_TRUE(ros::service::call("/yamabico_base_emulator/set_scenario", srv));
    ASSERT_TRUE(srv.response.success) << srv.response.message;
    const size_t n = events.size();  // the reset of the previous episode comes first
    ASSERT_TRUE(waitFor(
        [&] {
          for (size_t i = n; i < events.size(); ++i) {
            if (events[i].outcome != EpisodeEvent::RESET) return true;
          }
          return false;
        },
        episode_timeout))
        << "attempt " << a << ": no episode end within " << episode_timeout << " s";
    for (size_t i = n; i < events.size(); ++i) {
      if (events[i].outcome == EpisodeEvent::RESET) continue;
      std::printf("attempt %d: %s after %u steps (%.1f s)\n", a, events[i].outcome_name.c_str(), events[i].steps,
                  events[i].duration);
      if (events[i].outcome == EpisodeEvent::SUCCESS) ++successes;
      break;
    }
  }
  EXPECT_GE(successes, 1);
  ASSERT_TRUE(w.freshDiagnostics());
  EXPECT_TRUE(w.connected());
  EXPECT_EQ(w.driver.num("bad crc"), 0.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_base_policy");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
