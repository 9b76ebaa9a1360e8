// The host side (HostLink) against the emulated base (BaseEmulator) through a real pseudo-terminal,
// in one process without ROS: handshake, commands, both watchdogs, faults counted on both sides,
// silence and disconnect recovered from.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "yamabico_rl/base/emulator.h"
#include "yamabico_rl/base/host_link.h"
#include "yamabico_rl/common/params.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;
using namespace yamabico_rl::base;
using Clock = std::chrono::steady_clock;

namespace {

sim::Scenario openField() {
  sim::Scenario s;
  s.robot = sim::Pose2D{1.0, 1.5, 0.0};
  s.target_x = 2.6;
  s.target_y = 2.6;
  return s;
}

class LinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    link_ = "/tmp/yamabico_test_base_" + std::to_string(getpid());
    emu_cfg_.link = link_;
    host_cfg_.port = link_;
    host_cfg_.reconnect_min = 0.02;
    host_cfg_.reconnect_max = 0.2;
  }
  void start() {
    BaseEmulator::Callbacks cb;
    cb.on_motors = [this](const sim::WheelLevels& l, Clock::time_point t) {
      motors_ = l;
      motors_changed_ = t;
    };
    emu_ = std::make_unique<BaseEmulator>(emu_cfg_, sim_cfg_, cb);
    emu_->startScenario(openField());
    emu_->open();
    HostLink::Callbacks hcb;
    hcb.on_odometry = [this](const Odometry& o, Clock::time_point) { ++odometry_; last_odom_ = o; };
    hcb.on_sonar = [this](const Sonar& s, Clock::time_point) { ++sonar_; last_sonar_ = s; };
    host_ = std::make_unique<HostLink>(host_cfg_, hcb);
  }
  /** Runs both sides until `cond` holds or `timeout` [s] passes; `host_alive` false stops the host. */
  bool runUntil(const std::function<bool()>& cond, double timeout, bool host_alive = true) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout);
    while (Clock::now() < end) {
      const auto now = Clock::now();
      if (host_alive) host_->process(now);
      emu_->process(Clock::now());
      if (cond()) return true;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return cond();
  }
  bool connected() { return host_->state() == LinkState::kConnected; }
  static WheelCmd wheels(int16_t left_mm_s, int16_t right_mm_s) {
    WheelCmd c;
    c.left_mm_s = left_mm_s;
    c.right_mm_s = right_mm_s;
    return c;
  }
  /** Sends (left, right) [mm/s] now and runs both sides until the emulated motors show `levels`. */
  bool drive(int16_t left, int16_t right, const sim::WheelLevels& levels) {
    host_->setCommand(wheels(left, right), Clock::now());
    return runUntil([&] { return motors_ == levels; }, 1.0);
  }

  std::string link_;
  EmulatorConfig emu_cfg_;
  sim::SimConfig sim_cfg_;
  HostLinkConfig host_cfg_;
  std::unique_ptr<BaseEmulator> emu_;
  std::unique_ptr<HostLink> host_;
  sim::WheelLevels motors_;
  Clock::time_point motors_changed_;
  int odometry_ = 0, sonar_ = 0;
  Odometry last_odom_;
  Sonar last_sonar_;
};

}  // namespace

TEST_F(LinkTest, HandshakeThenDataFlows) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0)) << host_->lastError();
  EXPECT_EQ(host_->version().sonar_count, 12);
  EXPECT_EQ(host_->version().ticks_per_metre, 10000u);
  EXPECT_EQ(host_->version().watchdog_ms, 300);  // what the host asked for
  ASSERT_TRUE(runUntil([&] { return odometry_ >= 5 && sonar_ >= 3 && host_->hasStatus(); }, 3.0));
  EXPECT_EQ(last_sonar_.count, 12);
  EXPECT_TRUE(host_->lastStatus().flags & Status::kHostSession);
  EXPECT_EQ(host_->decoderStats().errors(), 0u);
  EXPECT_EQ(host_->stats().missed, 0u);
  EXPECT_EQ(emu_->decoderStats().errors(), 0u);
  ASSERT_TRUE(runUntil([&] { return host_->stats().rtt >= 0; }, 2.0));
  EXPECT_LT(host_->stats().rtt, 0.1);
}

TEST_F(LinkTest, CommandsDriveTheWheelsAndTheHostWatchdogStopsThem) {
  host_cfg_.cmd_timeout = 0.3;
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0)) << host_->lastError();
  ASSERT_TRUE(drive(200, 200, {1, 1}));
  const auto last_cmd = Clock::now();
  host_->setCommand(wheels(200, 200), last_cmd);
  // The encoders count forward.
  const int32_t ticks0 = last_odom_.left_ticks;
  ASSERT_TRUE(runUntil([&] { return last_odom_.left_ticks > ticks0 + 100; }, 1.0));
  ASSERT_TRUE(runUntil([&] { return motors_ == sim::WheelLevels{0, 0}; }, 2.0));
  const double stopped_after = std::chrono::duration<double>(motors_changed_ - last_cmd).count();
  EXPECT_GE(stopped_after, 0.3 - 0.01);
  EXPECT_LE(stopped_after, 0.3 + 0.05);
  EXPECT_TRUE(host_->watchdogActive());
  EXPECT_EQ(host_->stats().watchdog_stops, 1u);
  EXPECT_FALSE(emu_->watchdogStopped());  // the host's watchdog acted, not the base's
}

TEST_F(LinkTest, BaseWatchdogStopsTheMotorsWhenTheHostGoesQuiet) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  ASSERT_TRUE(drive(-200, 200, {-1, 1}));
  const auto quiet = Clock::now();  // the host process hangs from here on
  ASSERT_TRUE(runUntil([&] { return motors_ == sim::WheelLevels{0, 0}; }, 2.0, false));
  const double after = std::chrono::duration<double>(motors_changed_ - quiet).count();
  EXPECT_LE(after, 0.3 + 0.02);  // base_watchdog (0.3 s) from the last command frame
  EXPECT_TRUE(emu_->watchdogStopped());
  EXPECT_EQ(emu_->stats().watchdog_stops, 1u);
}

TEST_F(LinkTest, InjectedGarbageAndBadCrcsAreCountedExactly) {
  emu_cfg_.garbage_prob = 0.3;
  emu_cfg_.bad_crc_prob = 0.1;
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  emu_->setFaults(true);
  ASSERT_TRUE(runUntil([&] { return emu_->stats().injected_bad_crc >= 10; }, 10.0));
  emu_->setFaults(false);
  const int odom_before = odometry_;
  ASSERT_TRUE(runUntil([&] { return odometry_ > odom_before + 3; }, 2.0));
  EXPECT_TRUE(connected());
  EXPECT_EQ(host_->stats().link_losses, 0u);
  EXPECT_EQ(host_->decoderStats().bad_crc, emu_->stats().injected_bad_crc);
  EXPECT_EQ(host_->decoderStats().garbage_bytes, emu_->stats().injected_garbage_bytes);
  EXPECT_EQ(host_->decoderStats().truncated + host_->decoderStats().oversized, 0u);
  EXPECT_EQ(host_->stats().missed, emu_->stats().injected_bad_crc);
}

TEST_F(LinkTest, DroppedAndTruncatedFramesShowAsMissed) {
  emu_cfg_.drop_prob = 0.05;
  emu_cfg_.truncate_prob = 0.05;
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  emu_->setFaults(true);
  ASSERT_TRUE(runUntil([&] { return emu_->stats().injected_truncated >= 5 && emu_->stats().injected_dropped >= 5; }, 15.0));
  emu_->setFaults(false);
  const int odom_before = odometry_;
  ASSERT_TRUE(runUntil([&] { return odometry_ > odom_before + 3; }, 2.0));
  EXPECT_TRUE(connected());
  EXPECT_EQ(host_->stats().missed, emu_->stats().injected_dropped + emu_->stats().injected_truncated);
  EXPECT_GE(host_->decoderStats().truncated + host_->decoderStats().bad_crc, 1u);
  EXPECT_LE(host_->decoderStats().errors(), emu_->stats().injected_truncated);
}

TEST_F(LinkTest, SilenceLosesTheLinkAndItComesBack) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  emu_->setSilent(true);
  ASSERT_TRUE(runUntil([&] { return !connected(); }, 2.0));
  EXPECT_EQ(host_->stats().link_losses, 1u);
  EXPECT_NE(host_->lastError().find("silent"), std::string::npos) << host_->lastError();
  emu_->setSilent(false);
  ASSERT_TRUE(runUntil([&] { return connected(); }, 5.0)) << host_->lastError();
}

TEST_F(LinkTest, DisconnectIsReportedAndRecoveredWhenThePortReturns) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  ASSERT_TRUE(drive(200, 200, {1, 1}));
  emu_->close();  // the device vanishes: the emulated motors stop with it
  EXPECT_EQ(motors_, (sim::WheelLevels{0, 0}));
  ASSERT_TRUE(runUntil([&] { return host_->state() == LinkState::kClosed; }, 1.0));
  EXPECT_FALSE(host_->lastError().empty());
  // Reopen attempts fail while the device is away, with a bounded backoff.
  ASSERT_TRUE(runUntil([&] { return host_->stats().open_failures >= 3; }, 2.0));
  emu_->open();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0)) << host_->lastError();
  EXPECT_EQ(host_->stats().link_losses, 1u);
  // A fresh command drives again after the reconnect.
  ASSERT_TRUE(drive(200, 200, {1, 1}));
}

TEST_F(LinkTest, RefusedFramesGetErrors) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  host_->setCommand(wheels(900, 0), Clock::now());  // above the base's 500 mm/s: the host clamps it
  ASSERT_TRUE(runUntil([&] { return host_->stats().clamped >= 1; }, 1.0));
  EXPECT_EQ(host_->command().left_mm_s, 500);
  EXPECT_EQ(emu_->stats().errors_sent, 0u);
}

TEST_F(LinkTest, ShutdownSendsStop) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  ASSERT_TRUE(drive(200, 200, {1, 1}));
  host_->shutdown();
  ASSERT_TRUE(runUntil([&] { return motors_ == sim::WheelLevels{0, 0}; }, 0.1, false));
  EXPECT_FALSE(emu_->watchdogStopped());  // the stop frame, not the watchdog
}

// MOTORS through the emulated base: disabled, the wheels stop at once and stay stopped whatever is
// commanded (the base's STATUS says so); enabled, the next command drives.
TEST_F(LinkTest, DisabledMotorsStayStoppedUntilEnabled) {
  start();
  ASSERT_TRUE(runUntil([&] { return connected(); }, 3.0));
  ASSERT_TRUE(drive(200, 200, {1, 1}));
  host_->setMotorsEnabled(false, Clock::now());
  ASSERT_TRUE(runUntil([&] { return motors_ == sim::WheelLevels{0, 0}; }, 0.5));
  ASSERT_TRUE(runUntil([&] { return !emu_->motorsEnabled(); }, 0.5));
  ASSERT_TRUE(runUntil([&] { return host_->hasStatus() && (host_->lastStatus().flags & Status::kMotorsDisabled); }, 2.0));
  const uint64_t commands = emu_->stats().commands;
  for (int i = 0; i < 10; ++i) {
    host_->setCommand(wheels(200, -200), Clock::now());
    runUntil([] { return false; }, 0.03);
  }
  EXPECT_GT(emu_->stats().commands, commands);  // the base kept getting (stop) commands
  EXPECT_EQ(motors_, (sim::WheelLevels{0, 0}));
  EXPECT_FALSE(emu_->watchdogStopped());
  host_->setMotorsEnabled(true, Clock::now());
  ASSERT_TRUE(drive(200, -200, {1, -1}));
  EXPECT_TRUE(emu_->motorsEnabled());
  EXPECT_FALSE(host_->baseLacksMotors());
}

TEST(HostLinkConfig, BadValuesAreRefused) {
  HostLinkConfig c;
  c.baud = 12345;
  EXPECT_THROW(c.check(), ParamError);
  c = HostLinkConfig();
  c.cmd_period = 0.6;
  EXPECT_THROW(c.check(), ParamError);
  c = HostLinkConfig();
  c.base_watchdog = 0.05;
  EXPECT_THROW(c.check(), ParamError);
  c = HostLinkConfig();
  c.port = "";
  EXPECT_THROW(c.check(), ParamError);
  EXPECT_NO_THROW(HostLinkConfig().check());
}

TEST(HostLinkPort, MissingDeviceIsAnErrorNotACrash) {
  HostLinkConfig c;
  c.port = "/nonexistent/ttyUSB9";
  std::vector<std::pair<std::string, long long>> failed;  // what the node logs
  HostLink::Callbacks cb;
  cb.on_open_failed = [&](const std::string& e, long long n) { failed.emplace_back(e, n); };
  HostLink h(c, cb);
  const Clock::time_point t0 = Clock::now();
  h.process(t0);
  EXPECT_EQ(h.state(), LinkState::kClosed);
  EXPECT_NE(h.lastError().find("/nonexistent/ttyUSB9"), std::string::npos);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].first, h.lastError());
  EXPECT_EQ(failed[0].second, 1);
  h.process(t0 + std::chrono::seconds(60));  // past the back-off: a second attempt, counted in a row
  ASSERT_EQ(failed.size(), 2u);
  EXPECT_EQ(failed[1].second, 2);
  c.port = "/dev/null";  // not a terminal
  HostLink h2(c);
  h2.process(Clock::now());
  EXPECT_NE(h2.lastError().find("not a terminal"), std::string::npos) << h2.lastError();
}

// reset_random without a seed (BaseEmulator::startNextScenario) places episode e's own random
// scenario, the one yamabico_sim and the trainer draw for episode e, and ends the running episode.
TEST(BaseEmulatorScenarios, TheNextScenarioIsTheSimulatorsForThatEpisode) {
  sim::SimConfig sc;
  sc.seed = 42;
  auto drawn = [&](uint64_t episode) {
    return sim::ScenarioGenerator(sc, streamSeed(static_cast<uint64_t>(sc.seed), episode, kStreamScenario)).next();
  };
  BaseEmulator emu(EmulatorConfig{}, sc);
  EXPECT_EQ(emu.episode(), 0u);
  EXPECT_TRUE(emu.world().scenario() == drawn(0));
  emu.startNextScenario();
  EXPECT_EQ(emu.episode(), 1u);
  EXPECT_EQ(emu.stats().episodes, 1u);  // the first ended as a reset
  EXPECT_TRUE(emu.world().scenario() == drawn(1));
  emu.startNextScenario();
  EXPECT_EQ(emu.episode(), 2u);
  EXPECT_TRUE(emu.world().scenario() == drawn(2));
  EXPECT_FALSE(drawn(1) == drawn(2));
}
