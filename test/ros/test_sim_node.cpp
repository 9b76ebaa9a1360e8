// rostest: the simulator node's services and parameter checks.
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cstdio>

#include "test_common.h"
#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/ResetRandom.h"
#include "yamabico_rl/SetScenario.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/WheelCommand.h"

using yamabico_rl::test::waitFor;

namespace {

yamabico_rl::Scenario scenario(double x, double y, double theta) {
  yamabico_rl::Scenario s;
  s.robot.x = x;
  s.robot.y = y;
  s.robot.theta = theta;
  s.target_x = 2.5;
  s.target_y = 2.5;
  s.obstacle_shape = "cylinder";
  s.obstacle_x = 1.5;
  s.obstacle_y = 2.2;
  s.obstacle_width = s.obstacle_height = 0.3;
  return s;
}

}  // namespace

TEST(SimNode, SetScenarioPlacesTheRobotExactly) {
  ros::NodeHandle nh;
  nav_msgs::Odometry::ConstPtr truth;
  std::vector<yamabico_rl::EpisodeEvent::ConstPtr> events;
  ros::Subscriber s1 = nh.subscribe<nav_msgs::Odometry>("ground_truth", 10, [&](const nav_msgs::Odometry::ConstPtr& m) { truth = m; });
  ros::Subscriber s2 = nh.subscribe<yamabico_rl::EpisodeEvent>("episode", 10, [&](const yamabico_rl::EpisodeEvent::ConstPtr& m) { events.push_back(m); });
  ASSERT_TRUE(ros::service::waitForService("yamabico_sim/set_scenario", ros::Duration(20)));
  ASSERT_TRUE(waitFor([&] { return s1.getNumPublishers() > 0 && s2.getNumPublishers() > 0; }));

  yamabico_rl::SetScenario srv;
  srv.request.scenario = scenario(0.7, 0.8, 1.25);
  ASSERT_TRUE(ros::service::call("yamabico_sim/set_scenario", srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  // The first ground truth after the reset: the robot stands where it was put (no command is sent).
  ASSERT_TRUE(waitFor([&] { return truth && std::fabs(truth->pose.pose.position.x - 0.7) < 1e-6; }));
  EXPECT_NEAR(truth->pose.pose.position.y, 0.8, 1e-6);
  EXPECT_NEAR(2 * std::atan2(truth->pose.pose.orientation.z, truth->pose.pose.orientation.w), 1.25, 1e-6);
  ASSERT_TRUE(waitFor([&] { return !events.empty(); }));
  EXPECT_EQ(events.back()->outcome_name, "reset");

  // A scenario that overlaps is refused with a reason, and the robot stays where it was.
  srv.request.scenario = scenario(2.4, 2.4, 0.0);
  ASSERT_TRUE(ros::service::call("yamabico_sim/set_scenario", srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("overlaps the target"), std::string::npos) << srv.response.message;
  srv.request.scenario = scenario(1.0, 1.0, 0.0);
  srv.request.scenario.obstacle_shape = "pyramid";
  ASSERT_TRUE(ros::service::call("yamabico_sim/set_scenario", srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("pyramid"), std::string::npos) << srv.response.message;
  truth.reset();
  ASSERT_TRUE(waitFor([&] { return truth != nullptr; }));
  EXPECT_NEAR(truth->pose.pose.position.x, 0.7, 1e-6);
}

TEST(SimNode, ResetRandomWithASeedIsReproducible) {
  yamabico_rl::ResetRandom a, b;
  a.request.seed = b.request.seed = 1234;
  ASSERT_TRUE(ros::service::call("yamabico_sim/reset_random", a));
  ASSERT_TRUE(ros::service::call("yamabico_sim/reset_random", b));
  EXPECT_EQ(a.response.scenario.robot.x, b.response.scenario.robot.x);
  EXPECT_EQ(a.response.scenario.target_y, b.response.scenario.target_y);
  EXPECT_EQ(a.response.scenario.obstacle_shape, b.response.scenario.obstacle_shape);
}

TEST(SimNode, OutOfRangeWheelCommandsAreDroppedNotApplied) {
  // Real-time node: a (5, 5) command must not move the robot.
  ros::NodeHandle nh;
  nav_msgs::Odometry::ConstPtr truth;
  ros::Subscriber s = nh.subscribe<nav_msgs::Odometry>("ground_truth", 10, [&](const nav_msgs::Odometry::ConstPtr& m) { truth = m; });
  ros::Publisher pub = nh.advertise<yamabico_rl::WheelCommand>("wheel_cmd", 10);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; }));
  yamabico_rl::SetScenario srv;
  srv.request.scenario = scenario(1.0, 1.0, 0.0);
  ASSERT_TRUE(ros::service::call("yamabico_sim/set_scenario", srv));
  yamabico_rl::WheelCommand bad;
  bad.left = 5;
  bad.right = 5;
  for (int i = 0; i < 10; ++i) {
    pub.publish(bad);
    ros::WallDuration(0.05).sleep();
  }
  truth.reset();
  ASSERT_TRUE(waitFor([&] { return truth != nullptr; }));
  EXPECT_NEAR(truth->pose.pose.position.x, 1.0, 1e-6);
  // A good command does move it (the same topic, the same node).
  yamabico_rl::WheelCommand good;
  good.left = good.right = 1;
  ASSERT_TRUE(waitFor([&] {
    pub.publish(good);
    return truth && truth->pose.pose.position.x > 1.02;
  }));
}

TEST(SimNode, BadParameterStopsTheNodeNamingIt) {
  // Run a second simulator with a bad parameter: it must exit non-zero and name the parameter.
  FILE* p = popen("rosrun yamabico_rl yamabico_sim __name:=bad_sim _camera/width:=0 2>&1", "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof(buf), p)) out += buf;
  const int status = pclose(p);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("camera/width"), std::string::npos) << out;
  p = popen("rosrun yamabico_rl yamabico_sim __name:=bad_sim2 _sonar/rayz:=3 2>&1", "r");
  out.clear();
  while (fgets(buf, sizeof(buf), p)) out += buf;
  EXPECT_NE(pclose(p), 0);
  EXPECT_NE(out.find("unknown parameter '/bad_sim2/sonar/rayz'"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
