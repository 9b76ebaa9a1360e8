// rostest (base_watchdog.test): the driver against the emulator: commands, odometry and sonar as the
// simulator publishes them, dropped bad commands, and the command watchdog's timing.
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Range.h>

#include <cmath>
#include <cstdio>

#include "test_base_common.h"
#include "yamabico_rl/SonarArray.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

class BaseWatchdog : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh, pnh("~");
    pnh.param("cmd_timeout", cmd_timeout_, 0.5);
    pnh.param("control_period", control_period_, 0.2);
    odom_sub_ = nh.subscribe<nav_msgs::Odometry>("odom", 10, [this](const nav_msgs::Odometry::ConstPtr& m) {
      odom_ = *m;
      ++odom_count_;
    });
    sonar_sub_ = nh.subscribe<SonarArray>("sonar", 10, [this](const SonarArray::ConstPtr& m) {
      sonar_ = *m;
      ++sonar_count_;
    });
    range_sub_ = nh.subscribe<sensor_msgs::Range>("sonar/range_3", 10, [this](const sensor_msgs::Range::ConstPtr& m) {
      range_ = *m;
      ++range_count_;
    });
    twist_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    ASSERT_TRUE(waitFor([&] { return watcher_.connected() && watcher_.motors_seen; }, 15.0))
        << "driver: " << watcher_.driver.message;
    ASSERT_TRUE(waitFor([&] { return source_.connected() && twist_pub_.getNumSubscribers() > 0; }, 5.0));
  }
  double cmd_timeout_ = 0.5, control_period_ = 0.2;
  test::BaseWatcher watcher_;
  test::CommandSource source_{10.0};
  ros::Subscriber odom_sub_, sonar_sub_, range_sub_;
  ros::Publisher twist_pub_;
  nav_msgs::Odometry odom_;
  SonarArray sonar_;
  sensor_msgs::Range range_;
  int odom_count_ = 0, sonar_count_ = 0, range_count_ = 0;
};

}  // namespace

TEST_F(BaseWatchdog, OdometryAndSonarAsTheSimulatorPublishesThem) {
  ASSERT_TRUE(waitFor([&] { return odom_count_ >= 5 && sonar_count_ >= 3 && range_count_ >= 1; }, 5.0));
  EXPECT_EQ(odom_.header.frame_id, "odom");
  EXPECT_EQ(odom_.child_frame_id, "base_link");
  ASSERT_EQ(sonar_.ranges.size(), 12u);
  ASSERT_EQ(sonar_.angles.size(), 12u);
  EXPECT_EQ(sonar_.header.frame_id, "base_link");
  EXPECT_NEAR(sonar_.angles[0], -M_PI / 2, 1e-5);
  EXPECT_NEAR(sonar_.angles[3], 0.0, 1e-5);
  EXPECT_NEAR(sonar_.angles[6], M_PI / 2, 1e-5);
  EXPECT_FLOAT_EQ(sonar_.max_range, 2.5f);
  for (float r : sonar_.ranges) {
    EXPECT_GE(r, 0.0f);
    EXPECT_LE(r, 2.5f);
  }
  EXPECT_EQ(range_.header.frame_id, "sonar_3");
  EXPECT_EQ(range_.radiation_type, sensor_msgs::Range::ULTRASOUND);
  EXPECT_NEAR(range_.field_of_view, M_PI / 6, 1e-5);
}

TEST_F(BaseWatchdog, CommandsDriveTheMotorsAndTheWatchdogStopsThem) {
  source_.left = source_.right = 1;
  source_.enabled = true;
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(1, 1); }, 2.0));
  // The robot drives forward: the encoders' odometry says so.
  ASSERT_TRUE(waitFor([&] { return odom_.twist.twist.linear.x > 0.15; }, 2.0)) << odom_.twist.twist.linear.x;
  const double x0 = odom_.pose.pose.position.x;
  ASSERT_TRUE(waitFor([&] { return odom_.pose.pose.position.x > x0 + 0.05; }, 2.0));

  source_.enabled = false;  // the policy falls silent
  const double last = source_.last_sent.toSec();
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(0, 0); }, cmd_timeout_ + 2.0));
  const double stopped_after = watcher_.motors.header.stamp.toSec() - last;
  std::printf("watchdog: motors stopped %.3f s after the last command (cmd_timeout %.2f s)\n", stopped_after, cmd_timeout_);
  RecordProperty("stopped_after_ms", static_cast<int>(std::lround(1000 * stopped_after)));
  EXPECT_GE(stopped_after, cmd_timeout_ - 0.05) << "stopped before the watchdog was due";
  EXPECT_LE(stopped_after, cmd_timeout_ + control_period_) << "watchdog too late";
  ASSERT_TRUE(watcher_.freshDiagnostics());
  EXPECT_GE(watcher_.driver.num("watchdog stops"), 1.0);
  EXPECT_EQ(watcher_.driver.get("watchdog active"), "True");
  EXPECT_EQ(watcher_.emulator.get("watchdog stopped"), "False");  // the driver's stop, not the base's
  ASSERT_TRUE(waitFor([&] { return std::abs(odom_.twist.twist.linear.x) < 1e-3; }, 2.0));
}

TEST_F(BaseWatchdog, TeleopTwistIsMappedToTheNearestLevels) {
  geometry_msgs::Twist t;
  t.linear.x = 0.18;
  twist_pub_.publish(t);
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(1, 1); }, 2.0));
  t.linear.x = 0.0;
  t.angular.z = 1.2;  // wheels -+0.204 m/s
  twist_pub_.publish(t);
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(-1, 1); }, 2.0));
  t.angular.z = 0.3;  // wheels -+0.05 m/s: below half a level
  twist_pub_.publish(t);
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(0, 0); }, 0.3));  // sooner than the watchdog
}

TEST_F(BaseWatchdog, BadLevelsAreDroppedAndCounted) {
  source_.left = source_.right = -1;
  source_.enabled = true;
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(-1, -1); }, 2.0));
  source_.enabled = false;
  ros::NodeHandle nh;
  ros::Publisher bad = nh.advertise<WheelCommand>("wheel_cmd", 10);
  ASSERT_TRUE(waitFor([&] { return bad.getNumSubscribers() > 0; }, 5.0));
  WheelCommand c;
  c.left = 2;
  c.right = 0;
  bad.publish(c);
  ASSERT_TRUE(waitFor([&] { return watcher_.driver.num("dropped commands") >= 1.0; }, 3.0));
  // The bad command changed nothing: the motors stop only by the watchdog.
  EXPECT_FALSE(watcher_.motorsAre(1, 0));
  ASSERT_TRUE(waitFor([&] { return watcher_.motorsAre(0, 0); }, 3.0));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_base_watchdog");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
