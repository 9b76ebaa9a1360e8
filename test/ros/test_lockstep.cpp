// rostest: in lockstep mode /clock advances by exactly one control period per wheel command, and
// never otherwise (not while idle, not on a dropped command, not on a reset).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "test_common.h"
#include "yamabico_rl/ResetRandom.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/WheelCommand.h"

using yamabico_rl::test::waitFor;

TEST(Lockstep, OneControlPeriodPerCommand) {
  ros::NodeHandle nh;
  double period = 0;
  ASSERT_TRUE(ros::param::get("/yamabico_sim/control_period", period));
  std::vector<ros::Time> clocks;
  std::vector<ros::Time> sonar_stamps;
  ros::Subscriber c = nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const rosgraph_msgs::Clock::ConstPtr& m) { clocks.push_back(m->clock); });
  ros::Subscriber s = nh.subscribe<yamabico_rl::SonarArray>("sonar", 100, [&](const yamabico_rl::SonarArray::ConstPtr& m) { sonar_stamps.push_back(m->header.stamp); });
  ros::Publisher pub = nh.advertise<yamabico_rl::WheelCommand>("wheel_cmd", 10);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0 && !clocks.empty() && !sonar_stamps.empty(); }, 20));

  // Idle: the node republishes its sensors after lockstep_kick, but the clock stays put.
  const ros::Time start = clocks.back();
  const size_t seen = sonar_stamps.size();
  ASSERT_TRUE(waitFor([&] { return sonar_stamps.size() > seen; }, 5));
  EXPECT_EQ(clocks.back(), start);
  EXPECT_EQ(sonar_stamps.back(), start);

  // A dropped (invalid) command does not advance it either.
  yamabico_rl::WheelCommand bad;
  bad.left = 3;
  pub.publish(bad);
  EXPECT_FALSE(waitFor([&] { return clocks.back() != start; }, 0.5));

  // Each valid command advances exactly one control period, answered by one sonar message.
  ros::Time t = start;
  const yamabico_rl::WheelCommand::_left_type levels[][2] = {{1, 1}, {-1, 1}, {0, 0}, {1, -1}, {1, 0}};
  for (int i = 0; i < 25; ++i) {
    yamabico_rl::WheelCommand cmd;
    cmd.left = levels[i % 5][0];
    cmd.right = levels[i % 5][1];
    const size_t n = sonar_stamps.size();
    pub.publish(cmd);
    ASSERT_TRUE(waitFor([&] { return sonar_stamps.size() > n; }, 5)) << "no answer to command " << i;
    t += ros::Duration(period);
    EXPECT_NEAR((clocks.back() - t).toSec(), 0.0, 1e-6) << "command " << i;
    EXPECT_NEAR((sonar_stamps.back() - t).toSec(), 0.0, 1e-6) << "command " << i;
  }
  // A reset does not move the clock.
  const ros::Time before = clocks.back();
  yamabico_rl::ResetRandom srv;
  srv.request.seed = 5;
  ASSERT_TRUE(ros::service::call("yamabico_sim/reset_random", srv));
  EXPECT_FALSE(waitFor([&] { return clocks.back() != before; }, 0.5));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_lockstep");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
