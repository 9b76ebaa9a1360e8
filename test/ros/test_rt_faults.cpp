// rostest rt_faults.test: stale and out-of-order messages, a clock jump back (a restarted
// simulator's /clock), empty images, and the real-time deadline accounting of q_policy.
// Simulated time: this test publishes /clock itself. The nodes (rt_faults.test):
//   exact/q_policy      exact stamps (lockstep pairing)
//   rt_stop/q_policy    real-time pairing, control_period 0.1 s, on_missing_state stop, max_state_age 1 s
//   rt_hold/q_policy    the same with hold (max_hold_periods 3)
//   vis/target_tracker, son/sonar_quantizer
// Every node must survive every case and go on answering.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "test_common.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/WheelCommand.h"

using namespace yamabico_rl;
using yamabico_rl::test::waitFor;

namespace {

ros::Publisher& clockPub() {
  static ros::Publisher p = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 1, true);
  return p;
}

void setClock(double t) {
  rosgraph_msgs::Clock c;
  c.clock = ros::Time(t);
  clockPub().publish(c);
}

TargetObservation obs(double t, int state = 4, bool visible = true, double cx = 0.5) {
  TargetObservation m;
  m.header.stamp = ros::Time(t);
  m.state = static_cast<uint8_t>(state);
  m.visible = visible;
  m.cx_norm = cx;
  m.size_measure = 0.3;
  return m;
}

SonarState sonarState(double t, int state = 10) {
  SonarState m;
  m.header.stamp = ros::Time(t);
  m.state = static_cast<uint16_t>(state);
  m.state_count = 224;
  m.zone = state >= 96 ? SonarState::NEAR : SonarState::FAR;
  return m;
}

/** The last /diagnostics values of the status whose name contains `name`. */
class Diagnostics {
 public:
  explicit Diagnostics(const std::string& name) : name_(name) {
    sub_ = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) {
            if (s.name.find(name_) == std::string::npos) continue;
            for (const auto& kv : s.values) values_[kv.key] = kv.value;
          }
        });
  }
  double number(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? std::numeric_limits<double>::quiet_NaN() : std::stod(it->second);
  }
  /** Waits until the value of `key` is at least `min`. */
  bool waitAtLeast(const std::string& key, double min, double timeout = 15.0) {
    return waitFor([&] { return number(key) >= min; }, timeout);
  }

 private:
  std::string name_;
  ros::Subscriber sub_;
  std::map<std::string, std::string> values_;
};

/** A q_policy under test: its inputs and the commands it sends. */
class Policy {
 public:
  explicit Policy(const std::string& ns) : nh_(ns), diag_(ns + "/q_policy") {
    po_ = nh_.advertise<TargetObservation>("target/observation", 10);
    ps_ = nh_.advertise<SonarState>("sonar/state", 10);
    sub_ = nh_.subscribe<WheelCommand>("wheel_cmd", 1000, [this](const WheelCommand::ConstPtr& m) { cmds.push_back(*m); });
  }
  bool up() {
    return waitFor([&] { return po_.getNumSubscribers() > 0 && ps_.getNumSubscribers() > 0 && sub_.getNumPublishers() > 0; },
                   30.0);
  }
  /** Publishes a pair at t; returns whether a command with stamp t came. */
  bool pair(double t, double timeout = 10.0) {
    po_.publish(obs(t));
    ps_.publish(sonarState(t));
    return commandAt(t, timeout);
  }
  bool commandAt(double t, double timeout) {
    return waitFor([&] {
      for (const WheelCommand& c : cmds) {
        if (c.header.stamp == ros::Time(t)) return true;
      }
      return false;
    }, timeout);
  }
  /** Index just after the first command with stamp t (size() when none). */
  size_t after(double t) const {
    for (size_t i = 0; i < cmds.size(); ++i) {
      if (cmds[i].header.stamp == ros::Time(t)) return i + 1;
    }
    return cmds.size();
  }
  size_t countAt(double t) const {
    size_t n = 0;
    for (const WheelCommand& c : cmds) n += c.header.stamp == ros::Time(t);
    return n;
  }

  ros::NodeHandle nh_;
  ros::Publisher po_, ps_;
  ros::Subscriber sub_;
  std::vector<WheelCommand> cmds;
  Diagnostics diag_;
};

}  // namespace

TEST(PolicyFaults, ExactPairingIgnoresStaleHalvesAndPairsAgainAfterAClockJumpBack) {
  setClock(100.0);
  Policy p("exact");
  ASSERT_TRUE(p.up()) << "exact/q_policy did not come up";
  ASSERT_TRUE(p.pair(100.0));
  ASSERT_TRUE(p.pair(100.2));
  // An observation and a sonar state older than what was answered: stale, ignored.
  const size_t n = p.cmds.size();
  p.po_.publish(obs(99.8));
  p.ps_.publish(sonarState(99.8));
  EXPECT_FALSE(p.commandAt(99.8, 1.0)) << "a stale pair was answered";
  EXPECT_EQ(p.cmds.size(), n);
  ASSERT_TRUE(p.diag_.waitAtLeast("stale or unpaired messages", 2)) << "stale halves not counted";
  // Ordinary operation goes on.
  ASSERT_TRUE(p.pair(100.4));
  // The simulator restarts: its clock starts again at 1.0. The node notices (its diagnostics
  // timer looks at the clock every second), restarts the pairing, and answers the new time line.
  setClock(1.0);
  ASSERT_TRUE(p.diag_.waitAtLeast("clock jumps back (pairing restarted)", 1)) << "the jump back was not seen";
  EXPECT_TRUE(p.pair(1.0)) << "no command after the clock jump back";
  EXPECT_TRUE(p.pair(1.2));
  EXPECT_EQ(p.countAt(1.0), 1u);
  EXPECT_EQ(p.countAt(1.2), 1u);
}

TEST(PolicyFaults, RealTimeDropsStaleAndOutOfOrderHalvesAndStopsWhenStatesStop) {
  setClock(200.5);
  Policy p("rt_stop");
  ASSERT_TRUE(p.up()) << "rt_stop/q_policy did not come up";
  // Older than max_state_age (1 s) by the node's clock: stale, dropped.
  p.po_.publish(obs(199.0));
  p.ps_.publish(sonarState(199.0));
  EXPECT_FALSE(p.commandAt(199.0, 1.0)) << "a stale pair was answered";
  ASSERT_TRUE(p.diag_.waitAtLeast("stale messages older than max_state_age (dropped)", 2)) << "not counted";
  ASSERT_TRUE(p.pair(200.0));
  ASSERT_TRUE(p.pair(200.1));
  // An observation older than the last one seen: out of order, dropped; its sonar half waits and
  // pairs with the next fresh observation.
  p.po_.publish(obs(200.05));
  p.ps_.publish(sonarState(200.2));
  EXPECT_FALSE(p.commandAt(200.2, 0.3)) << "an out-of-order observation made a pair";
  ASSERT_TRUE(p.diag_.waitAtLeast("out-of-order messages (dropped)", 1)) << "not counted";
  p.po_.publish(obs(200.2));
  EXPECT_TRUE(p.commandAt(200.2, 10.0)) << "the fresh observation did not complete the pair";
  // No more states: every control period (0.1 s) without one is counted and answered with a stop
  // (0/0, stamped with the clock, 200.5), never with the last state's command.
  const size_t fresh = p.after(200.2);
  ASSERT_TRUE(waitFor([&] { return p.cmds.size() >= fresh + 3; }, 10.0)) << "no stop commands";
  for (size_t i = fresh; i < p.cmds.size(); ++i) {
    EXPECT_EQ(p.cmds[i].left, 0);
    EXPECT_EQ(p.cmds[i].right, 0);
    EXPECT_EQ(p.cmds[i].header.stamp, ros::Time(200.5));
  }
  ASSERT_TRUE(p.diag_.waitAtLeast("deadline: periods stopped", 3));
  EXPECT_GE(p.diag_.number("deadline: periods without a fresh state"), 3);
  EXPECT_EQ(p.diag_.number("deadline: periods held"), 0);
  // States again: answered as before.
  EXPECT_TRUE(p.pair(200.6));
}

TEST(PolicyFaults, RealTimeHoldResendsTheLastCommandThenStops) {
  setClock(200.5);
  Policy p("rt_hold");
  ASSERT_TRUE(p.up()) << "rt_hold/q_policy did not come up";
  ASSERT_TRUE(p.pair(200.0));
  ASSERT_TRUE(p.pair(200.1));
  const size_t fresh = p.after(200.1);
  const WheelCommand last = p.cmds[fresh - 1];
  // max_hold_periods 3: three re-sends of the last command (its stamp), then stops (the clock's).
  ASSERT_TRUE(waitFor([&] { return p.cmds.size() >= fresh + 5; }, 10.0)) << "nothing sent while states were missing";
  for (size_t i = fresh; i < fresh + 5; ++i) {
    if (i < fresh + 3) {
      EXPECT_EQ(p.cmds[i].header.stamp, last.header.stamp) << i - fresh;
      EXPECT_EQ(p.cmds[i].left, last.left);
      EXPECT_EQ(p.cmds[i].right, last.right);
    } else {
      EXPECT_EQ(p.cmds[i].header.stamp, ros::Time(200.5)) << i - fresh;
      EXPECT_EQ(p.cmds[i].left, 0);
      EXPECT_EQ(p.cmds[i].right, 0);
    }
  }
  ASSERT_TRUE(p.diag_.waitAtLeast("deadline: periods stopped", 2));
  EXPECT_GE(p.diag_.number("deadline: periods held"), 3);  // 4 if the machine was slow between the two pairs
  // A fresh state ends the run of missed periods.
  ASSERT_TRUE(p.pair(200.6));
}

// (Times after the policy cases': the tracker's diagnostics run on a simulated-time timer.)
TEST(TrackerFaults, OutOfOrderEmptyImagesAndAClockJumpBack) {
  setClock(500.0);
  ros::NodeHandle nh("vis");
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>("camera/image_raw", 20);
  std::vector<TargetObservation> got;
  ros::Subscriber sub = nh.subscribe<TargetObservation>("target/observation", 100,
                                                        [&](const TargetObservation::ConstPtr& m) { got.push_back(*m); });
  Diagnostics diag("vis/target_tracker");
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));
  auto image = [](double t, int w, int h) {
    sensor_msgs::ImagePtr m(new sensor_msgs::Image);
    m->header.stamp = ros::Time(t);
    m->width = w;
    m->height = h;
    m->encoding = "bgr8";
    m->step = 3 * w;
    m->data.assign(static_cast<size_t>(3 * w * h), 120);
    return m;
  };
  auto answered = [&](double t, double timeout) {
    return waitFor([&] {
      for (const TargetObservation& o : got) {
        if (o.header.stamp == ros::Time(t)) return true;
      }
      return false;
    }, timeout);
  };
  pub.publish(image(500.0, 160, 120));
  ASSERT_TRUE(answered(500.0, 10.0));
  pub.publish(image(500.2, 160, 120));
  ASSERT_TRUE(answered(500.2, 10.0));
  // Out of order: the tracker keeps no order (each image on its own); it answers with the image's
  // stamp, and q_policy drops the observation by that stamp.
  pub.publish(image(499.9, 160, 120));
  EXPECT_TRUE(answered(499.9, 10.0));
  // Empty images (0x0, no data): dropped and counted, no observation.
  pub.publish(image(500.4, 0, 0));
  EXPECT_FALSE(answered(500.4, 0.5));
  // The tracker reports on simulated time: let the clock run for its diagnostics.
  double now = 500.4;
  EXPECT_TRUE(waitFor([&] {
    setClock(now += 0.05);
    ros::WallDuration(0.02).sleep();
    return diag.number("frames dropped total (encoding / malformed)") >= 1;
  }, 15.0)) << "the empty image was not counted";
  // Clock jump back: images answered as before. (Its diagnostics, on a simulated-time timer, stay
  // silent until the clock passes the time of their next report again.)
  setClock(1.0);
  pub.publish(image(1.0, 160, 120));
  EXPECT_TRUE(answered(1.0, 10.0));
}

TEST(QuantizerFaults, OutOfOrderAllNanAndAClockJumpBack) {
  setClock(600.0);
  ros::NodeHandle nh("son");
  ros::Publisher pub = nh.advertise<SonarArray>("sonar", 20);
  std::vector<SonarState> got;
  ros::Subscriber sub = nh.subscribe<SonarState>("sonar/state", 100, [&](const SonarState::ConstPtr& m) { got.push_back(*m); });
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));
  auto array = [](double t, float r) {
    SonarArray a;
    a.header.stamp = ros::Time(t);
    a.ranges.assign(12, r);
    a.max_range = 2.5f;
    return a;
  };
  auto answer = [&](double t, double timeout, SonarState* out) {
    return waitFor([&] {
      for (const SonarState& s : got) {
        if (s.header.stamp == ros::Time(t)) {
          if (out) *out = s;
          return true;
        }
      }
      return false;
    }, timeout);
  };
  pub.publish(array(600.0, 1.5f));
  ASSERT_TRUE(answer(600.0, 10.0, nullptr));
  // Out of order: answered with its own stamp (q_policy orders by stamp).
  pub.publish(array(599.0, 1.5f));
  EXPECT_TRUE(answer(599.0, 10.0, nullptr));
  // Every reading NaN: all seven front sonars taken as occupied, the node goes on.
  pub.publish(array(600.2, std::numeric_limits<float>::quiet_NaN()));
  SonarState s;
  ASSERT_TRUE(answer(600.2, 10.0, &s));
  EXPECT_EQ(s.zone, SonarState::NEAR);
  EXPECT_EQ(s.code, 0x7f);
  EXPECT_EQ(s.invalid_mask, 0x7f);
  // Clock jump back.
  setClock(1.0);
  pub.publish(array(1.0, 1.5f));
  ASSERT_TRUE(answer(1.0, 10.0, &s));
  EXPECT_EQ(s.zone, SonarState::FAR);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_rt_faults");
  ros::NodeHandle nh;
  setClock(1.0);
  return RUN_ALL_TESTS();
}
