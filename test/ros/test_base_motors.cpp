// rostest (base_motors.test): ~disable_motors / ~enable_motors of the driver, through the emulated
// base, while a command source keeps asking to drive: the wheels stop at once and stay stopped until
// enabled; /diagnostics of both nodes and the motors/marker for rviz show the state.
#include <std_srvs/Trigger.h>
#include <visualization_msgs/Marker.h>

#include "test_base_common.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

bool trigger(const std::string& service, std::string* message = nullptr) {
  std_srvs::Trigger t;
  if (!ros::service::waitForService(service, ros::Duration(5.0))) return false;
  if (!ros::service::call(service, t)) return false;
  if (message) *message = t.response.message;
  return t.response.success;
}

TEST(BaseMotors, DisabledMotorsStayStoppedWhateverIsCommandedUntilEnabled) {
  ros::NodeHandle nh;
  test::BaseWatcher watcher;
  test::CommandSource source(10.0);
  visualization_msgs::Marker marker;
  int markers = 0;
  ros::Subscriber marker_sub = nh.subscribe<visualization_msgs::Marker>(
      "motors/marker", 10, [&](const visualization_msgs::Marker::ConstPtr& m) { marker = *m; ++markers; });
  ASSERT_TRUE(waitFor([&] { return watcher.connected() && watcher.motors_seen && source.connected(); }, 15.0))
      << "driver: " << watcher.driver.message;
  ASSERT_TRUE(waitFor([&] { return markers > 0; }, 5.0)) << "no motors/marker (latched)";
  EXPECT_EQ(marker.action, visualization_msgs::Marker::DELETE);

  source.left = 1;
  source.right = 1;
  source.enabled = true;
  ASSERT_TRUE(waitFor([&] { return watcher.motorsAre(1, 1); }, 3.0));

  std::string message;
  ASSERT_TRUE(trigger("/yamabico_base/disable_motors", &message));
  EXPECT_NE(message.find("disabled"), std::string::npos) << message;
  // Stopped at once (one frame on the pty, not a watchdog period).
  ASSERT_TRUE(waitFor([&] { return watcher.motorsAre(0, 0); }, 0.3));
  // ... and kept stopped: 2 s of commands to drive change nothing (the condition must not come).
  source.left = -1;
  EXPECT_FALSE(waitFor([&] { return !watcher.motorsAre(0, 0); }, 2.0));
  ASSERT_TRUE(watcher.freshDiagnostics());
  EXPECT_EQ(watcher.driver.get("motors"), "disabled");
  EXPECT_EQ(watcher.driver.level, diagnostic_msgs::DiagnosticStatus::WARN) << watcher.driver.message;
  EXPECT_NE(watcher.driver.message.find("motors disabled"), std::string::npos) << watcher.driver.message;
  EXPECT_EQ(watcher.driver.get("motors held by stop commands only"), "False");
  EXPECT_EQ(watcher.emulator.get("motors enabled"), "False");
  EXPECT_NE(watcher.driver.get("base flags").find("MOTORS_DISABLED"), std::string::npos)
      << watcher.driver.get("base flags");
  EXPECT_EQ(watcher.driver.get("watchdog active"), "False");  // the commands kept coming
  ASSERT_TRUE(waitFor([&] { return marker.action == visualization_msgs::Marker::ADD; }, 2.0));
  EXPECT_EQ(marker.text, "MOTORS OFF");
  EXPECT_EQ(marker.header.frame_id, "base_link");

  ASSERT_TRUE(trigger("/yamabico_base/enable_motors"));
  ASSERT_TRUE(waitFor([&] { return watcher.motorsAre(-1, 1); }, 1.0));
  ASSERT_TRUE(watcher.freshDiagnostics());
  EXPECT_EQ(watcher.driver.get("motors"), "enabled");
  EXPECT_EQ(watcher.emulator.get("motors enabled"), "True");
  ASSERT_TRUE(waitFor([&] { return marker.action == visualization_msgs::Marker::DELETE; }, 2.0));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_base_motors");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
