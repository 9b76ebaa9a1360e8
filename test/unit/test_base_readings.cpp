// The host side (HostLink) against a scripted base on a pseudo-terminal, on a synthetic clock: each
// reading that docs/PROTOCOL.md decides (its changelog names them) is checked here as the host does
// it: when WHEEL_CMD is written and how its period keeps its phase, the handshake timeout after a
// link loss, an incompatible VERSION, sequence numbers across a reopen, a SONAR whose count differs
// from VERSION's, and MOTORS. Times are the test's own (process(now) with a made-up now), so no
// figure here depends on the machine's speed.
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/host_link.h"
#include "yamabico_rl/base/protocol.h"
#include "yamabico_rl/base/serial_port.h"

using namespace yamabico_rl::base;
using Clock = std::chrono::steady_clock;

namespace {

Clock::duration ms(double v) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(v));
}

/** @brief The base's end of the pty, played by the test: reads the host's frames, writes its own. */
class ScriptedBase {
 public:
  explicit ScriptedBase(const std::string& link) { pty_.open(link); }
  /** Frames the host has written, waiting up to @p timeout [s] for the first. */
  std::vector<Frame> read(double timeout = 0.5) {
    std::vector<Frame> out;
    pollfd p{pty_.fd(), POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout * 1000)) <= 0) return out;
    uint8_t buf[4096];
    for (;;) {
      std::string err;
      const ssize_t n = pty_.readAvailable(buf, sizeof buf, &err);
      if (n <= 0) break;
      decoder_.feed(buf, static_cast<size_t>(n), out);
      pollfd q{pty_.fd(), POLLIN, 0};
      if (poll(&q, 1, 20) <= 0) break;  // the rest of what the host wrote in this call
    }
    return out;
  }
  /** The first frame of type M among what the host wrote (waiting up to @p timeout). */
  template <class M>
  bool readMessage(M& m, double timeout = 0.5) {
    for (const Frame& f : read(timeout)) {
      if (parse(f, m) == ParseResult::kOk) return true;
    }
    return false;
  }
  template <class M>
  void send(const M& m) {
    std::vector<uint8_t> bytes;
    encode(m, seq_++, bytes);
    std::string err;
    ASSERT_EQ(pty_.writeSome(bytes.data(), bytes.size(), &err), static_cast<ssize_t>(bytes.size())) << err;
  }
  static Version version(uint8_t major = kProtocolMajor, uint8_t sonars = 12) {
    Version v;
    v.major = major;
    v.sonar_count = sonars;
    v.watchdog_ms = 300;
    v.ticks_per_metre = 10000;
    v.max_wheel_speed_mm_s = 500;
    v.odom_rate_hz = 20;
    v.sonar_rate_hz = 10;
    v.status_rate_hz = 2;
    return v;
  }
  uint8_t seq_ = 0;

 private:
  PseudoTerminal pty_;
  FrameDecoder decoder_;
};

class ReadingsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    link_ = "/tmp/yamabico_test_readings_" + std::to_string(getpid());
    cfg_.port = link_;
    cfg_.link_timeout = 60.0;  // the scripted base sends only what a test asks it to
    cfg_.cmd_timeout = 30.0;
    cfg_.reconnect_min = 0.1;
    cfg_.reconnect_max = 2.0;
    base_ = std::make_unique<ScriptedBase>(link_);
  }
  void TearDown() override { host_.reset(); }  // its shutdown's stop reaches the callbacks: before sent_ goes
  void makeHost() {
    HostLink::Callbacks cb;
    cb.on_command_sent = [this](const WheelCmd& c, Clock::time_point) { sent_.push_back({now_, c}); };
    cb.on_sonar = [this](const Sonar&, Clock::time_point) { ++sonars_; };
    host_ = std::make_unique<HostLink>(cfg_, cb);
    t0_ = Clock::now();  // not before the host's own start: it opens the port from then on
    now_ = t0_;
  }
  /** Advances the synthetic clock to t0 + @p t_ms and runs the host once. */
  void at(double t_ms) {
    now_ = t0_ + ms(t_ms);
    host_->process(now_);
  }
  /** Opens the host's port, answers its HELLO with @p v; the host is connected at t0 + 1 ms. */
  void connect(const Version& v = ScriptedBase::version()) {
    if (!host_) makeHost();
    at(0);
    Hello h;
    ASSERT_TRUE(base_->readMessage(h)) << host_->lastError();
    base_->send(v);
    host_->waitInput(1.0);
    at(1);
    ASSERT_EQ(host_->state(), LinkState::kConnected) << host_->lastError();
  }
  /** Times [ms after t0] of the WHEEL_CMD frames written from @p from_ms on. */
  std::vector<double> sendTimes(double from_ms = 0) const {
    std::vector<double> t;
    for (const auto& s : sent_) {
      const double v = std::chrono::duration<double, std::milli>(s.first - t0_).count();
      if (v >= from_ms) t.push_back(v);
    }
    return t;
  }
  static double maxGap(const std::vector<double>& t) {
    double g = 0;
    for (size_t i = 1; i < t.size(); ++i) g = std::max(g, t[i] - t[i - 1]);
    return g;
  }
  static WheelCmd wheels(int16_t l, int16_t r) {
    WheelCmd c;
    c.left_mm_s = l;
    c.right_mm_s = r;
    return c;
  }

  std::string link_;
  HostLinkConfig cfg_;
  std::unique_ptr<ScriptedBase> base_;
  std::unique_ptr<HostLink> host_;
  Clock::time_point t0_ = Clock::now();
  Clock::time_point now_ = t0_;
  std::vector<std::pair<Clock::time_point, WheelCmd>> sent_;
  int sonars_ = 0;
};

}  // namespace

// An unchanged command arriving at 10 Hz causes no frames of its own: 20 WHEEL_CMD frames a second
// (the periodic re-send), not 20 + 10.
TEST_F(ReadingsTest, AnUnchangedCommandIsCarriedByThePeriodicResendAlone) {
  connect();
  for (int t = 2; t <= 2001; ++t) {
    now_ = t0_ + ms(t);
    if (t % 100 == 2) host_->setCommand(wheels(200, 200), now_);
    host_->process(now_);
  }
  const std::vector<double> t = sendTimes(2);
  EXPECT_GE(t.size(), 39u);
  EXPECT_LE(t.size(), 41u);
  EXPECT_LE(maxGap(t), 51.0);
}

// A command that differs from the one in force is written at once (at the setCommand() instant);
// after it the next re-send is cmd_period later, so no gap exceeds the period.
TEST_F(ReadingsTest, AChangedCommandIsWrittenAtOnce) {
  connect();
  std::vector<double> changes;
  for (int t = 2; t <= 2001; ++t) {
    now_ = t0_ + ms(t);
    if (t % 100 == 30) {
      host_->setCommand((t / 100) % 2 ? wheels(0, 0) : wheels(200, 200), now_);
      changes.push_back(t);
    }
    host_->process(now_);
  }
  const std::vector<double> t = sendTimes(2);
  for (double c : changes) EXPECT_TRUE(std::find(t.begin(), t.end(), c) != t.end()) << "no frame at " << c << " ms";
  EXPECT_LE(maxGap(t), 51.0);
  EXPECT_LE(t.size(), 2 * changes.size() + 1);  // each change, and one re-send between two changes
}

// process() called every 7 ms: the re-sends stay on the 50 ms grid (a late call does not move it),
// 200 frames in 10 s, not 10 s / 56 ms = 178.
TEST_F(ReadingsTest, ThePeriodKeepsItsPhase) {
  connect();
  host_->setCommand(wheels(200, 200), now_);
  for (double t = 8; t <= 10001; t += 7) at(t);
  const std::vector<double> t = sendTimes(2);  // the periodic re-sends
  ASSERT_GE(t.size(), 2u);
  const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  EXPECT_NEAR(mean, 50.0, 0.1);
  EXPECT_GE(t.size(), 199u);
  EXPECT_LE(t.size(), 201u);
  EXPECT_LE(maxGap(t), 57.0);  // at most one call interval late, never accumulating
}

// The handshake that follows a link loss has the same handshake_timeout as the first: no VERSION
// within it and the port is closed and reopened after the backoff.
TEST_F(ReadingsTest, TheHandshakeTimeoutAppliesAfterALinkLoss) {
  cfg_.link_timeout = 0.5;
  connect();
  at(600);  // the base silent for 0.6 s
  ASSERT_EQ(host_->state(), LinkState::kHandshaking);
  at(600 + 1900);
  EXPECT_EQ(host_->state(), LinkState::kHandshaking);
  at(600 + 2100);
  EXPECT_EQ(host_->state(), LinkState::kClosed);
  EXPECT_NE(host_->lastError().find("no answer to HELLO"), std::string::npos) << host_->lastError();
  at(600 + 2100 + 150);  // after reconnect_min: reopened, a new handshake
  EXPECT_EQ(host_->state(), LinkState::kHandshaking);
  EXPECT_EQ(host_->stats().opens, 2u);
}

// A VERSION of another major version closes the port; it is reopened reconnect_max later.
TEST_F(ReadingsTest, AnIncompatibleVersionClosesThePort) {
  makeHost();
  at(0);
  Hello h;
  ASSERT_TRUE(base_->readMessage(h));
  base_->send(ScriptedBase::version(2));
  host_->waitInput(1.0);
  at(1);
  EXPECT_EQ(host_->state(), LinkState::kIncompatible);
  EXPECT_NE(host_->lastError().find("protocol 2."), std::string::npos) << host_->lastError();
  at(1500);
  EXPECT_EQ(host_->stats().opens, 1u);  // still closed
  at(2100);
  EXPECT_EQ(host_->stats().opens, 2u);
  EXPECT_EQ(host_->state(), LinkState::kHandshaking);
}

// SEQ does not restart: the host's counter runs on across a reopen, and a base whose counter
// restarted (its VERSION with SEQ 0) costs no "missed" frames: the VERSION is the new baseline.
TEST_F(ReadingsTest, SequenceNumbersRunOnAndTheVersionIsTheBaseline) {
  cfg_.link_timeout = 0.5;
  base_->seq_ = 200;
  connect();
  Status s;
  for (int i = 0; i < 5; ++i) base_->send(s);
  host_->waitInput(1.0);
  at(2);
  EXPECT_EQ(host_->stats().missed, 0u);
  // The base falls silent and comes back restarted: the host's next HELLO, a VERSION with SEQ 0.
  std::vector<Frame> before = base_->read(0.2);
  ASSERT_FALSE(before.empty());
  const uint8_t last_host_seq = before.back().seq;
  at(600);
  ASSERT_EQ(host_->state(), LinkState::kHandshaking);
  Hello h;
  std::vector<Frame> hello = base_->read(0.5);
  ASSERT_FALSE(hello.empty());
  EXPECT_EQ(static_cast<uint8_t>(hello.back().seq - last_host_seq), 2u);  // stop, then HELLO: SEQ runs on
  base_->seq_ = 0;
  base_->send(ScriptedBase::version());
  for (int i = 0; i < 3; ++i) base_->send(s);
  host_->waitInput(1.0);
  at(601);
  ASSERT_EQ(host_->state(), LinkState::kConnected);
  EXPECT_EQ(host_->stats().missed, 0u);
  // A real gap after the baseline is counted.
  base_->seq_ = 10;
  base_->send(s);
  host_->waitInput(1.0);
  at(602);
  EXPECT_EQ(host_->stats().missed, 6u);
}

// A SONAR frame with another count than VERSION's sonar_count is dropped whole and counted.
TEST_F(ReadingsTest, ASonarFrameWithAnotherCountIsDropped) {
  connect(ScriptedBase::version(kProtocolMajor, 12));
  Sonar s;
  s.count = 7;
  base_->send(s);
  s.count = 12;
  base_->send(s);
  host_->waitInput(1.0);
  at(2);
  EXPECT_EQ(host_->stats().sonar_mismatch, 1u);
  EXPECT_EQ(host_->stats().bad_payload, 0u);
  EXPECT_EQ(sonars_, 1);
}

// Motors off: MOTORS(0) and a stop at once, stop whatever is commanded, MOTORS(0) again after a new
// handshake; on: MOTORS(1), and the next command drives.
TEST_F(ReadingsTest, DisabledMotorsHoldStopUntilEnabled) {
  cfg_.link_timeout = 0.5;
  connect();
  host_->setCommand(wheels(200, 200), now_);
  base_->read(0.2);
  host_->setMotorsEnabled(false, now_);
  EXPECT_EQ(host_->command(), wheels(0, 0));
  bool saw_off = false;
  for (const Frame& f : base_->read(0.5)) {
    Motors m;
    if (parse(f, m) == ParseResult::kOk) saw_off = m.enabled == 0;
  }
  EXPECT_TRUE(saw_off);
  for (int t = 2; t < 400; ++t) {
    if (t % 20 == 0) host_->setCommand(wheels(200, -200), now_);
    at(t);
  }
  for (size_t i = 1; i < sent_.size(); ++i) {
    if (sent_[i].first > t0_ + ms(1)) {
      EXPECT_EQ(sent_[i].second, wheels(0, 0));
    }
  }
  // A new session (the base restarted, HELLO enabled its motors): the host tells it again.
  base_->read(0.2);
  at(1000);
  ASSERT_EQ(host_->state(), LinkState::kHandshaking);
  base_->read(0.3);
  base_->send(ScriptedBase::version());
  host_->waitInput(1.0);
  at(1001);
  ASSERT_EQ(host_->state(), LinkState::kConnected);
  std::vector<Frame> after = base_->read(0.5);
  ASSERT_GE(after.size(), 2u);
  Motors m;
  ASSERT_EQ(parse(after[0], m), ParseResult::kOk) << msgTypeName(after[0].type);
  EXPECT_EQ(m.enabled, 0);
  // A 1.0 base refuses MOTORS: the host notes it and its stops hold the wheels.
  Error e;
  e.code = static_cast<uint8_t>(ErrorCode::kUnknownType);
  e.type = static_cast<uint8_t>(MsgType::kMotors);
  base_->send(e);
  host_->waitInput(1.0);
  at(1002);
  EXPECT_TRUE(host_->baseLacksMotors());
  host_->setMotorsEnabled(true, now_);
  ASSERT_TRUE(base_->readMessage(m));
  EXPECT_EQ(m.enabled, 1);
  host_->setCommand(wheels(200, -200), now_);
  EXPECT_EQ(host_->command(), wheels(200, -200));
  EXPECT_EQ(sent_.back().second, wheels(200, -200));
}
