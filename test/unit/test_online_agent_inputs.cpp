// learning::OnlineAgent on hand-made inputs (no master, no simulator): greedy execution and the stamps it
// carries, the episode boundary in every arrival order, the real-time pairing (out-of-order halves, the
// camera stamp of each step: the latency's start), the restart after the clock jumped back, and the
// learning rules one step at a time (lambda-returns at the episode's end, timeouts, the action mask, the
// stop at max_episodes).
#include "played_graph.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning;
using namespace yamabico_rl::test_graph;

namespace {
VisionInput vis(double t, int state, bool visible = true, double cx = 0.5) {
  VisionInput v;
  v.stamp = stampFromSeconds(t);
  v.state = state;
  v.visible = visible;
  v.cx_norm = cx;
  return v;
}
SonarInput son(double t, int state) {
  SonarInput s;
  s.stamp = stampFromSeconds(t);
  s.state = state;
  return s;
}
EpisodeInput ev(double t, uint32_t episode, sim::Outcome o) {
  EpisodeInput e;
  e.stamp = stampFromSeconds(t);
  e.episode = episode;
  e.outcome = o;
  return e;
}
}  // namespace

TEST(OnlineAgent, ExecuteModeIsGreedyAndCarriesStamps) {
  const int sonar_states = 96 + 128;
  learning::QTable q(11 * sonar_states, 9);
  learning::StateSpace sp(11, sonar_states);
  q.set(sp.index(4, 10), 8, 0.9);   // centre_medium, far 10: forward
  q.set(sp.index(0, 10), 3, 0.5);   // left_small: turn left (St/Bw ... whatever is largest)
  q.set(sp.index(9, 200), 1, 0.7);  // lost_left, near: Bw/St
  OnlineAgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  c.learning.reverse_actions = true;  // the hand-set greedy actions include backward moves
  OnlineAgent agent(c, table(q), sonar_states);
  auto one = [](const std::vector<AgentStep>& v) {
    EXPECT_EQ(v.size(), 1u);
    return v.empty() ? AgentStep() : v[0];
  };
  EXPECT_TRUE(agent.addSonar(son(1.0, 10)).empty());  // half a pair: nothing yet
  AgentStep st = one(agent.addVision(vis(1.0, 4)));
  EXPECT_EQ(st.role, AgentStep::Role::kDecide);
  EXPECT_EQ(st.action, 8);
  EXPECT_EQ(st.stamp, stampFromSeconds(1.0));
  EXPECT_EQ(st.state, sp.index(4, 10));
  // The other order of halves.
  EXPECT_TRUE(agent.addVision(vis(1.2, 0, true, 0.1)).empty());
  st = one(agent.addSonar(son(1.2, 10)));
  EXPECT_EQ(st.action, 3);
  EXPECT_EQ(st.stamp, stampFromSeconds(1.2));
  // Not visible: lost on the left (last seen at x 0.1), whatever the tracker says.
  EXPECT_TRUE(agent.addVision(vis(1.4, 10, false)).empty());
  st = one(agent.addSonar(son(1.4, 200)));
  EXPECT_EQ(st.vision, 9);
  EXPECT_EQ(st.action, 1);
  EXPECT_EQ(agent.counters().lost_side_disagreements, 1u);
  // The same stamp again (idle republication): no new decision, the last command to re-send.
  agent.addVision(vis(1.4, 9, false));
  st = one(agent.addSonar(son(1.4, 200)));
  EXPECT_EQ(st.role, AgentStep::Role::kRepeat);
  EXPECT_EQ(st.action, 1);
  EXPECT_EQ(agent.counters().decisions, 3u);
  // Older than what was released: dropped.
  EXPECT_TRUE(agent.addVision(vis(1.3, 4)).empty());
  EXPECT_EQ(agent.counters().stale_messages, 1u);
  // An unvisited state: ties broken at random but reproducibly.
  agent.addVision(vis(1.6, 5));
  const int a1 = one(agent.addSonar(son(1.6, 50))).action;
  OnlineAgent again(c, table(q), sonar_states);
  for (double t : {1.0, 1.2, 1.4}) {
    again.addVision(vis(t, 4));
    again.addSonar(son(t, 10));
  }
  again.addVision(vis(1.6, 5));
  EXPECT_EQ(one(again.addSonar(son(1.6, 50))).action, a1);
  EXPECT_THROW(agent.addSonar(son(2.0, sonar_states)), std::out_of_range);
}

TEST(OnlineAgent, EpisodeBoundaryInEveryOrder) {
  // Terminal pair and first pair share the stamp 2.0; the event may come before, between or after
  // the halves of the first pair, and before or after either half of the terminal pair (but before
  // the terminal pair is complete).
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 8, 0.5);
  q.set(sp.index(9, 11), 0, 0.5);
  q.set(sp.index(10, 11), 2, 0.5);
  OnlineAgentConfig c;
  c.learn = false;
  c.learning.reverse_actions = true;  // the hand-set greedy actions include backward moves
  c.vision.default_lost_side = "left";
  // Every order that keeps each topic's own order (1 before 3, 2 before 4) and brings the event
  // before the terminal pair is complete (before the later of 1 and 2).
  std::vector<int> order = {0, 1, 2, 3, 4};
  int tried = 0;
  do {
    auto pos = [&](int x) { return std::find(order.begin(), order.end(), x) - order.begin(); };
    if (pos(1) > pos(3) || pos(2) > pos(4) || pos(0) > std::max(pos(1), pos(2))) continue;
    ++tried;
    OnlineAgent agent(c, table(q), sonar_states);
    agent.addVision(vis(1.8, 4, true, 0.9));  // seen on the right
    ASSERT_EQ(agent.addSonar(son(1.8, 10)).at(0).action, 8);
    // 0 event, 1 terminal vision (target lost: right side remembered), 2 terminal sonar,
    // 3 first vision (lost: after the reset, the default left side), 4 first sonar
    std::vector<AgentStep> all;
    for (int i : order) {
      std::vector<AgentStep> got;
      switch (i) {
        case 0: got = agent.addEpisode(ev(2.0, 0, sim::Outcome::Timeout)); break;
        case 1: got = agent.addVision(vis(2.0, 10, false)); break;
        case 2: got = agent.addSonar(son(2.0, 11)); break;
        case 3: got = agent.addVision(vis(2.0, 10, false)); break;  // the tracker may not have reset yet
        case 4: got = agent.addSonar(son(2.0, 11)); break;
      }
      all.insert(all.end(), got.begin(), got.end());
    }
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].role, AgentStep::Role::kTerminal);
    EXPECT_EQ(all[0].vision, 10);
    EXPECT_EQ(all[0].outcome, sim::Outcome::Timeout);
    EXPECT_EQ(all[1].role, AgentStep::Role::kDecide);
    EXPECT_EQ(all[1].vision, 9);
    EXPECT_EQ(all[1].action, 0);
    EXPECT_EQ(all[1].episode, 1u);
    EXPECT_EQ(agent.episode(), 1u);
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(tried, 14);
}

TEST(OnlineAgent, ApproximatePairingForRealTime) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 8, 0.5);
  OnlineAgentConfig c;
  c.learn = false;
  c.sync_tolerance = 0.05;
  c.learning.repeat_until_change = false;
  OnlineAgent agent(c, table(q), sonar_states);
  EXPECT_TRUE(agent.addSonar(son(1.00, 10)).empty());
  EXPECT_TRUE(agent.addVision(vis(1.10, 4)).empty());  // 0.1 s apart: the sonar state is dropped
  const std::vector<AgentStep> st = agent.addSonar(son(1.12, 10));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].action, 8);
  EXPECT_EQ(st[0].stamp, stampFromSeconds(1.12));
  const std::vector<AgentStep> end = agent.addEpisode(ev(1.2, 0, sim::Outcome::Success));
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(end[0].role, AgentStep::Role::kTerminal);
  EXPECT_EQ(agent.log().successes(), 1);
}

// The trainer's options (experience replay, sample-average learning rates) are the learner's, whoever runs
// the loop: learning through the agent gives the in-process table with them too.
TEST(OnlineAgent, LearnModeWithLambdaAppliesTheReturnsAtTheEpisodesEnd) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  OnlineAgentConfig c;
  c.learn = true;
  c.learning.alpha = 0.5;
  c.learning.gamma = 0.9;
  c.learning.discount_per_period = false;
  c.learning.lambda = 0.5;
  c.learning.repeat_until_change = false;
  OnlineAgent agent(c, table(learning::QTable(11 * sonar_states, 9)), sonar_states);
  agent.addVision(vis(1.0, 4));
  const int a0 = agent.addSonar(son(1.0, 10)).at(0).action;
  agent.addVision(vis(1.2, 5));
  const int a1 = agent.addSonar(son(1.2, 10)).at(0).action;
  EXPECT_EQ(agent.counters().updates, 1u);  // counted ...
  EXPECT_EQ(tableOf(agent).touched(), 0);    // ... not applied yet
  agent.addEpisode(ev(1.4, 0, sim::Outcome::Success));
  agent.addVision(vis(1.4, 3));
  agent.addSonar(son(1.4, 10));
  // G1 = 1 (terminal); G0 = 0 + 0.9 ((1 - 0.5) Q(s1, a1) + 0.5 G1) = 0.45 with Q(s1, a1) = 0 before.
  EXPECT_DOUBLE_EQ(tableOf(agent).q(sp.index(5, 10), a1), 0.5);
  EXPECT_DOUBLE_EQ(tableOf(agent).q(sp.index(4, 10), a0), 0.5 * 0.45);
  EXPECT_EQ(tableOf(agent).touched(), 2);
}

// timeout_terminal: a timeout ends the episode in a state of value 0 instead of bootstrapping.
TEST(OnlineAgent, TimeoutTerminalStopsTheBootstrapOfATimeout) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  for (const bool terminal : {false, true}) {
    OnlineAgentConfig c;
    c.learn = true;
    c.learning.alpha = 0.5;
    c.learning.gamma = 0.9;
    c.learning.discount_per_period = false;
    c.learning.repeat_until_change = false;
    c.learning.lambda = 0.0;  // one-step: the timeout's update bootstraps (or not) on the state it stopped in
    c.learning.timeout_terminal = terminal;
    learning::QTable q(11 * sonar_states, 9);
    q.set(sp.index(5, 10), 8, 1.0);  // the state the timeout stops in has a value
    OnlineAgent agent(c, table(q), sonar_states);
    agent.addVision(vis(1.0, 4));
    const int a = agent.addSonar(son(1.0, 10)).at(0).action;
    agent.addEpisode(ev(1.2, 0, sim::Outcome::Timeout));
    agent.addVision(vis(1.2, 5));
    agent.addSonar(son(1.2, 10));
    EXPECT_DOUBLE_EQ(tableOf(agent).q(sp.index(4, 10), a), terminal ? 0.0 : 0.5 * 0.9 * 1.0) << terminal;
  }
}

// reverse_actions false: the three backward moves are never commanded, even where they are best.
TEST(OnlineAgent, WithoutReverseActionsTheBackwardMovesAreNeverCommanded) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 0, 0.9);  // Bw/Bw
  q.set(sp.index(4, 10), 6, 0.3);  // Fw/Bw, a turn in place: allowed
  OnlineAgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  c.learning.reverse_actions = false;
  OnlineAgent agent(c, table(q), sonar_states);
  agent.addVision(vis(1.0, 4));
  EXPECT_EQ(agent.addSonar(son(1.0, 10)).at(0).action, 6);
  c.learning.reverse_actions = true;
  OnlineAgent all(c, table(q), sonar_states);
  all.addVision(vis(1.0, 4));
  EXPECT_EQ(all.addSonar(son(1.0, 10)).at(0).action, 0);
}

TEST(OnlineAgent, LearnModeStopsAtMaxEpisodesAndUpdatesOnTheTerminalState) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  OnlineAgentConfig c;
  c.learn = true;
  c.max_episodes = 1;
  c.learning.alpha = 0.5;
  c.learning.lambda = 0.0;  // the paper's one-step rule: the update happens on the terminal state
  c.learning.repeat_until_change = true;
  OnlineAgent agent(c, table(learning::QTable(11 * sonar_states, 9)), sonar_states);
  agent.addVision(vis(1.0, 4));
  const int a = agent.addSonar(son(1.0, 10)).at(0).action;
  // Same state: the action is held (no update yet).
  agent.addVision(vis(1.2, 4));
  AgentStep h = agent.addSonar(son(1.2, 10)).at(0);
  EXPECT_EQ(h.role, AgentStep::Role::kHold);
  EXPECT_EQ(h.action, a);
  EXPECT_EQ(agent.counters().updates, 0u);
  // Success after two periods: Q = 0.5 * 1 (terminal: no bootstrap).
  agent.addEpisode(ev(1.4, 0, sim::Outcome::Success));
  agent.addVision(vis(1.4, 5));
  agent.addSonar(son(1.4, 10));
  EXPECT_DOUBLE_EQ(tableOf(agent).q(sp.index(4, 10), a), 0.5);
  EXPECT_TRUE(agent.done());
  // Done: the next episode's first state gets no command.
  agent.addVision(vis(1.4, 4));
  const std::vector<AgentStep> idle = agent.addSonar(son(1.4, 10));
  ASSERT_EQ(idle.size(), 1u);
  EXPECT_EQ(idle[0].role, AgentStep::Role::kIdle);
}

// --- real-time pairing and clock jumps -------------------------------------------------------------------

namespace {

constexpr int kSonarStates = 96 + 128;

VisionInput rtVis(double t, int state = 4, bool visible = true, double cx = 0.5) {
  VisionInput v;
  v.stamp = stampFromSeconds(t);
  v.state = state;
  v.visible = visible;
  v.cx_norm = cx;
  v.size_measure = 0.3;
  return v;
}

SonarInput rtSon(double t, int state = 10) {
  SonarInput s;
  s.stamp = stampFromSeconds(t);
  s.state = state;
  return s;
}

OnlineAgentConfig rtConfig(double sync_tolerance) {
  OnlineAgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  c.sync_tolerance = sync_tolerance;
  return c;
}

}  // namespace

TEST(OnlineAgent, RealTimePairingDropsOutOfOrderHalvesAndCarriesTheCameraStamp) {
  OnlineAgent agent(rtConfig(0.05), table(learning::QTable(11 * kSonarStates, 9)), kSonarStates);
  EXPECT_TRUE(agent.addVision(rtVis(10.00)).empty());
  std::vector<AgentStep> st = agent.addSonar(rtSon(10.01));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].stamp, stampFromSeconds(10.01));         // the later half
  EXPECT_EQ(st[0].vision_stamp, stampFromSeconds(10.00));  // the camera frame's
  EXPECT_EQ(agent.lastReleasedStamp(), stampFromSeconds(10.01));
  // An observation older than the last one seen: dropped, the sonar half waits for a fresh one.
  EXPECT_TRUE(agent.addVision(rtVis(9.95)).empty());
  EXPECT_EQ(agent.counters().out_of_order, 1u);
  EXPECT_TRUE(agent.addSonar(rtSon(10.10)).empty());
  EXPECT_TRUE(agent.addSonar(rtSon(10.05)).empty());  // older than the sonar 10.10: dropped too
  EXPECT_EQ(agent.counters().out_of_order, 2u);
  st = agent.addVision(rtVis(10.10));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].stamp, stampFromSeconds(10.10));
  EXPECT_EQ(agent.counters().states, 2u);
  // A camera frame older than the last pair but newer than the last frame is fresh (the sensors'
  // phases differ): accepted.
  EXPECT_TRUE(agent.addSonar(rtSon(10.20)).empty());
  st = agent.addVision(rtVis(10.18));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].vision_stamp, stampFromSeconds(10.18));
}

TEST(OnlineAgent, ExactPairingRestartsAfterAClockJumpBack) {
  OnlineAgent agent(rtConfig(0.0), table(learning::QTable(11 * kSonarStates, 9)), kSonarStates);
  for (double t : {100.0, 100.2}) {
    agent.addVision(rtVis(t));
    ASSERT_EQ(agent.addSonar(rtSon(t)).size(), 1u);
  }
  EXPECT_EQ(agent.addVision(rtVis(100.2, 4)).size(), 0u);  // half of a repetition
  // Before the restart, the new time line is stale.
  agent.addVision(rtVis(1.0));
  EXPECT_TRUE(agent.addSonar(rtSon(1.0)).empty());
  EXPECT_EQ(agent.counters().stale_messages, 2u);
  agent.restartPairing();  // the node saw /clock go back
  EXPECT_EQ(agent.counters().clock_jumps, 1u);
  EXPECT_EQ(agent.lastReleasedStamp(), 0);
  // The new time line pairs as from the start; the half left pending before the jump is gone.
  agent.addVision(rtVis(1.0));
  std::vector<AgentStep> st = agent.addSonar(rtSon(1.0));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].role, AgentStep::Role::kDecide);
  EXPECT_EQ(st[0].stamp, stampFromSeconds(1.0));
  agent.addVision(rtVis(1.2));
  EXPECT_EQ(agent.addSonar(rtSon(1.2)).size(), 1u);
  EXPECT_EQ(agent.counters().states, 4u);
}

