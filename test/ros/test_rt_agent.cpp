// PolicyAgent (no master): the real-time pairing's out-of-order rule, the camera stamp each step
// carries (the latency's start), and the restart of the pairing after the clock jumped back.
#include <gtest/gtest.h>

#include "yamabico_rl/ros/policy_ros.h"

using namespace yamabico_rl;

namespace {

constexpr int kSonarStates = 96 + 128;

VisionInput vis(double t, int state = 4, bool visible = true, double cx = 0.5) {
  VisionInput v;
  v.stamp = ros::Time(t);
  v.state = state;
  v.visible = visible;
  v.cx_norm = cx;
  v.size_measure = 0.3;
  return v;
}

SonarInput son(double t, int state = 10) {
  SonarInput s;
  s.stamp = ros::Time(t);
  s.state = state;
  return s;
}

AgentConfig config(double sync_tolerance) {
  AgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  c.sync_tolerance = sync_tolerance;
  return c;
}

}  // namespace

TEST(RtAgent, RealTimePairingDropsOutOfOrderHalvesAndCarriesTheCameraStamp) {
  PolicyAgent agent(config(0.05), learning::QTable(11 * kSonarStates, 9), kSonarStates);
  EXPECT_TRUE(agent.addVision(vis(10.00)).empty());
  std::vector<AgentStep> st = agent.addSonar(son(10.01));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].stamp, ros::Time(10.01));         // the later half
  EXPECT_EQ(st[0].vision_stamp, ros::Time(10.00));  // the camera frame's
  EXPECT_EQ(agent.lastReleasedStamp(), ros::Time(10.01));
  // An observation older than the last one seen: dropped, the sonar half waits for a fresh one.
  EXPECT_TRUE(agent.addVision(vis(9.95)).empty());
  EXPECT_EQ(agent.counters().out_of_order, 1u);
  EXPECT_TRUE(agent.addSonar(son(10.10)).empty());
  EXPECT_TRUE(agent.addSonar(son(10.05)).empty());  // older than the sonar 10.10: dropped too
  EXPECT_EQ(agent.counters().out_of_order, 2u);
  st = agent.addVision(vis(10.10));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].stamp, ros::Time(10.10));
  EXPECT_EQ(agent.counters().states, 2u);
  // A camera frame older than the last pair but newer than the last frame is fresh (the sensors'
  // phases differ): accepted.
  EXPECT_TRUE(agent.addSonar(son(10.20)).empty());
  st = agent.addVision(vis(10.18));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].vision_stamp, ros::Time(10.18));
}

TEST(RtAgent, ExactPairingRestartsAfterAClockJumpBack) {
  PolicyAgent agent(config(0.0), learning::QTable(11 * kSonarStates, 9), kSonarStates);
  for (double t : {100.0, 100.2}) {
    agent.addVision(vis(t));
    ASSERT_EQ(agent.addSonar(son(t)).size(), 1u);
  }
  EXPECT_EQ(agent.addVision(vis(100.2, 4)).size(), 0u);  // half of a repetition
  // Before the restart, the new time line is stale.
  agent.addVision(vis(1.0));
  EXPECT_TRUE(agent.addSonar(son(1.0)).empty());
  EXPECT_EQ(agent.counters().stale_messages, 2u);
  agent.restartPairing();  // the node saw /clock go back
  EXPECT_EQ(agent.counters().clock_jumps, 1u);
  EXPECT_TRUE(agent.lastReleasedStamp().isZero());
  // The new time line pairs as from the start; the half left pending before the jump is gone.
  agent.addVision(vis(1.0));
  std::vector<AgentStep> st = agent.addSonar(son(1.0));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].role, AgentStep::Role::kDecide);
  EXPECT_EQ(st[0].stamp, ros::Time(1.0));
  agent.addVision(vis(1.2));
  EXPECT_EQ(agent.addSonar(son(1.2)).size(), 1u);
  EXPECT_EQ(agent.counters().states, 4u);
}
