// rostest (base_reconnect.test): disconnect and silence are reported and recovered from.
#include "test_base_common.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

class BaseReconnect : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(waitFor([&] { return w_.connected() && w_.motors_seen && source_.connected(); }, 15.0)) << w_.driver.message;
    source_.left = source_.right = 1;
    source_.enabled = true;  // the policy keeps commanding throughout
    ASSERT_TRUE(waitFor([&] { return w_.motorsAre(1, 1); }, 2.0));
  }
  test::BaseWatcher w_;
  test::CommandSource source_{10.0};
};

TEST_F(BaseReconnect, DisconnectIsReportedAndRecoveredWhenThePortReturns) {
  const double losses0 = w_.driver.num("link losses");
  ASSERT_TRUE(w_.call("/yamabico_base_emulator/set_connected", false));
  // The motors stop with the link; the driver reports the loss and keeps retrying.
  ASSERT_TRUE(waitFor([&] { return w_.motorsAre(0, 0); }, 1.0));
  ASSERT_TRUE(waitFor([&] { return w_.driver.seen && !w_.connected(); }, 3.0));
  EXPECT_EQ(w_.driver.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(w_.driver.message.find("link"), std::string::npos) << w_.driver.message;
  EXPECT_FALSE(w_.driver.get("last error").empty());
  const double failures0 = w_.driver.num("open failures");
  ASSERT_TRUE(waitFor([&] { return w_.driver.num("open failures") >= failures0 + 2; }, 5.0))
      << "the driver should keep trying to reopen " << w_.driver.get("port");
  EXPECT_EQ(w_.driver.num("link losses"), losses0 + 1);

  ASSERT_TRUE(w_.call("/yamabico_base_emulator/set_connected", true));
  ASSERT_TRUE(waitFor([&] { return w_.connected(); }, 5.0)) << w_.driver.message;  // backoff <= reconnect_max 2 s
  EXPECT_EQ(w_.driver.level, diagnostic_msgs::DiagnosticStatus::OK) << w_.driver.message;
  // Still commanding: the motors follow again.
  ASSERT_TRUE(waitFor([&] { return w_.motorsAre(1, 1); }, 2.0));
}

TEST_F(BaseReconnect, SilentBaseIsReportedAndRecovered) {
  const double losses0 = w_.driver.num("link losses");
  ASSERT_TRUE(w_.call("/yamabico_base_emulator/set_silent", true));
  // A hung base obeys nothing: its own watchdog stops the motors.
  ASSERT_TRUE(waitFor([&] { return w_.motorsAre(0, 0); }, 1.0));
  ASSERT_TRUE(waitFor([&] { return !w_.connected(); }, 3.0));
  EXPECT_NE(w_.driver.get("last error").find("silent"), std::string::npos) << w_.driver.get("last error");
  EXPECT_EQ(w_.driver.num("link losses"), losses0 + 1);
  EXPECT_TRUE(waitFor([&] { return w_.emulator.get("watchdog stopped") == "True"; }, 2.0));
  ASSERT_TRUE(w_.call("/yamabico_base_emulator/set_silent", false));
  ASSERT_TRUE(waitFor([&] { return w_.connected(); }, 5.0)) << w_.driver.message;
  ASSERT_TRUE(waitFor([&] { return w_.motorsAre(1, 1); }, 2.0));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_base_reconnect");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
