// PolicyAgent (the q_policy node's logic, no master): the lockstep graph is played in process
// (simulator, tracker and quantizer on the core objects, each topic a queue) and its messages are
// delivered to the agent in many different orders; the agent must learn exactly the table of
// learning::learn, answer repeated stamps without a second decision, recover from late episode
// events without ever sending two commands for one control period, and act greedily in execute mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>

#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/ros/policy_ros.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/vision/blob_tracker.h"

using namespace yamabico_rl;

namespace {

const std::string kConfig = std::string(YAMABICO_SOURCE_DIR) + "/config";
const std::string kMap = kConfig + "/maps/default_12x8.map";

learning::TrainSetup shortRun(int seed, long long episodes, int max_steps) {
  learning::TrainSetup s = learning::loadTrainSetup(kConfig, kConfig + "/train.yaml");
  s.train.seed = seed;
  s.sim.seed = seed;
  s.train.lem = false;
  s.train.workers = 1;
  s.train.max_episodes = episodes;
  s.train.window = 1000;
  s.train.max_seconds = 1e6;
  s.sim.max_steps = max_steps;
  // Rewards that make many entries of a short run non-zero, so that any difference shows.
  s.train.learn.collision_reward = -0.5;
  s.train.learn.step_reward = -0.001;
  s.train.learn.boltzmann.t_start = 0.2;
  return s;
}

AgentConfig agentConfig(const learning::TrainSetup& s) {
  AgentConfig a;
  a.learn = true;
  a.seed = static_cast<uint64_t>(s.train.seed);
  a.learning = s.train.learn;
  a.max_episodes = s.train.max_episodes;
  a.window = s.train.window;
  a.target_success = s.train.target_success;
  a.vision = s.tracker.state;
  return a;
}

/** Options of the played graph. */
struct GraphOptions {
  bool event_first = true;       //!< the simulator publishes the event before the terminal sensors
  bool allow_late = false;       //!< the event may come after its terminal pair is complete
  double kick_prob = 0.0;        //!< chance that the simulator republishes its sensors while waiting
  double lose_command_prob = 0;  //!< chance that a command is lost (then the republication re-sends it)
  uint64_t order_seed = 1;       //!< seeds the delivery order
};

/**
 * The lockstep graph in process: yamabico_sim (lockstep, auto reset), target_tracker (its own
 * lost-side memory, reset when the event reaches it: before or after the terminal image, at
 * random), sonar_quantizer, and the topics between them and the agent as queues.
 */
class PlayedGraph {
 public:
  PlayedGraph(const learning::TrainSetup& setup, const sonar::KohonenMap& map, const GraphOptions& o)
      : setup_(setup), o_(o), world_(setup.sim), tracker_(setup.tracker), tracker_memory_(setup.tracker.state),
        quantizer_(map, setup.quantizer), order_(o.order_seed) {}

  /** Runs until the agent is done; returns false if the graph stalled. */
  bool run(PolicyAgent& agent) {
    startEpisode();
    publish();
    long long guard = 0;
    while (!agent.done() && ++guard < 10000000) {
      if (obs_.empty() && sonar_.empty() && events_.empty()) {
        if (!waiting_) return false;  // nothing in flight and nobody waits: stalled
        // The simulator is idle: its republication (the "kick").
        publish();
        ++kicks_;
        continue;
      }
      std::vector<AgentStep> steps = deliverOne(agent);
      for (const AgentStep& st : steps) handle(st);
    }
    return agent.done();
  }

  long long commands() const { return commands_; }
  long long unexpectedCommands() const { return unexpected_; }
  long long kicks() const { return kicks_; }
  long long episodes() const { return episode_; }

 private:
  struct Stamped {
    ros::Time stamp;
  };

  ros::Time stamp() const { return ros::Time(1.0) + ros::Duration(world_.time()); }

  void startEpisode() {
    sim::ScenarioGenerator gen(setup_.sim, streamSeed(static_cast<uint64_t>(setup_.train.seed), episode_, kStreamScenario));
    world_.reset(gen.next());
  }

  /** The sensors of the current world at the current stamp, through the tracker and the quantizer. */
  void publish() {
    const ros::Time t = stamp();
    std::vector<double> ranges;
    world_.sonarRanges(ranges);
    for (double& r : ranges) r = static_cast<float>(r);  // yamabico_rl/SonarArray carries float32
    SonarInput s;
    s.stamp = t;
    const sonar::SonarState ss = quantizer_.quantize(ranges.data() + setup_.quantizer.first_sonar);
    s.state = ss.state;
    s.zone = ss.zone == sonar::Zone::kFar ? 0 : 1;
    sonar_.push_back(s);
    cv::Mat image;
    world_.render(image);
    const vision::Detection d = tracker_.detect(image, vision::Encoding::Bgr8);
    if (tracker_reset_pending_ && !tracker_reset_after_) {
      tracker_memory_.reset();
      tracker_reset_pending_ = false;
    }
    VisionInput v;
    v.stamp = t;
    v.visible = d.visible;
    v.cx_norm = d.cx_norm;
    v.size_measure = d.size_measure;
    v.state = tracker_memory_.update(d.visible, d.cx_norm, d.size_measure);
    if (tracker_reset_pending_ && tracker_reset_after_) {
      tracker_memory_.reset();
      tracker_reset_pending_ = false;
    }
    obs_.push_back(v);
    waiting_ = true;
  }

  void publishEvent(sim::Outcome outcome) {
    EpisodeInput e;
    e.stamp = stamp();
    e.episode = static_cast<uint32_t>(episode_);
    e.outcome = outcome;
    events_.push_back(e);
    // The tracker's reset races with the terminal image.
    tracker_reset_pending_ = true;
    tracker_reset_after_ = std::bernoulli_distribution(0.5)(order_);
  }

  /** The simulator receives a command: one control period, then its sensors. */
  void command(int action) {
    if (!waiting_) {
      ++unexpected_;
      return;
    }
    ++commands_;
    if (o_.lose_command_prob > 0 && std::bernoulli_distribution(o_.lose_command_prob)(order_)) return;
    waiting_ = false;
    const sim::StepResult r = world_.step(learning::actionLevels(action));
    if (r.outcome == sim::Outcome::None) {
      publish();
      return;
    }
    if (o_.event_first) publishEvent(r.outcome);
    publish();  // the terminal sensors
    if (!o_.event_first) publishEvent(r.outcome);
    ++episode_;
    startEpisode();
    publish();  // the next episode's first sensors, same stamp
  }

  void handle(const AgentStep& st) {
    if (st.role == AgentStep::Role::kDecide || st.role == AgentStep::Role::kHold) {
      last_sent_ = st.stamp;
      command(st.action);
    } else if (st.role == AgentStep::Role::kRepeat && st.action >= 0 && st.stamp == last_sent_ && waiting_ &&
               st.stamp == stamp()) {
      // The wrapper re-sends after resend_after seconds of wall time; the simulator republishes
      // only after a longer silence, so a re-send happens exactly when the command was lost.
      command(st.action);
    }
  }

  /** Delivers the head of one queue, chosen at random (each topic keeps its own order). */
  std::vector<AgentStep> deliverOne(PolicyAgent& agent) {
    if (o_.kick_prob > 0 && waiting_ && std::bernoulli_distribution(o_.kick_prob)(order_)) {
      publish();
      ++kicks_;
    }
    std::vector<int> choices;
    if (!obs_.empty()) choices.push_back(0);
    if (!sonar_.empty()) choices.push_back(1);
    if (!events_.empty()) choices.push_back(2);
    int c = choices[std::uniform_int_distribution<size_t>(0, choices.size() - 1)(order_)];
    if (!o_.allow_late && !events_.empty() && c != 2) {
      // Deliver the event before the half that would complete its terminal pair.
      const ros::Time te = events_.front().stamp;
      const bool other_half_in = c == 0 ? sonar_delivered_at_(te) : obs_delivered_at_(te);
      const ros::Time th = c == 0 ? obs_.front().stamp : sonar_.front().stamp;
      if (th == te && other_half_in) c = 2;
    }
    if (c == 0) {
      const VisionInput v = obs_.front();
      obs_.pop_front();
      noteDelivered(delivered_obs_, v.stamp);
      return agent.addVision(v);
    }
    if (c == 1) {
      const SonarInput s = sonar_.front();
      sonar_.pop_front();
      noteDelivered(delivered_sonar_, s.stamp);
      return agent.addSonar(s);
    }
    const EpisodeInput e = events_.front();
    events_.pop_front();
    return agent.addEpisode(e);
  }

  static void noteDelivered(std::map<ros::Time, int>& m, const ros::Time& t) {
    ++m[t];
    while (m.size() > 4) m.erase(m.begin());
  }
  bool obs_delivered_at_(const ros::Time& t) const { return delivered_obs_.count(t) > 0; }
  bool sonar_delivered_at_(const ros::Time& t) const { return delivered_sonar_.count(t) > 0; }

  learning::TrainSetup setup_;
  GraphOptions o_;
  sim::World world_;
  vision::BlobTracker tracker_;
  vision::VisionState tracker_memory_;
  sonar::SonarQuantizer quantizer_;
  std::mt19937_64 order_;
  std::deque<VisionInput> obs_;
  std::deque<SonarInput> sonar_;
  std::deque<EpisodeInput> events_;
  std::map<ros::Time, int> delivered_obs_, delivered_sonar_;
  bool tracker_reset_pending_ = false, tracker_reset_after_ = false;
  bool waiting_ = false;
  ros::Time last_sent_;
  uint64_t episode_ = 0;
  long long commands_ = 0, unexpected_ = 0, kicks_ = 0;
};

struct InProcess {
  learning::QTable q{1, 1};
  learning::TrainSummary summary;
};

InProcess inProcess(const learning::TrainSetup& s, const sonar::KohonenMap& map) {
  InProcess r;
  r.q = learning::QTable(vision::kNumVisionStates * (map.nodeCount() + sonar::kNearCodes), learning::kNumActions,
                         s.train.learn.initial_q);
  std::vector<learning::CurvePoint> curve;
  learning::learn(s, map, r.q, curve, r.summary);
  return r;
}

long long differing(const learning::QTable& a, const learning::QTable& b) {
  long long n = 0;
  for (size_t i = 0; i < a.values().size(); ++i) n += a.values()[i] != b.values()[i];
  return n;
}

}  // namespace

TEST(PolicyAgent, EveryArrivalOrderLearnsTheInProcessTable) {
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  // The paper's decision structure and the trainer's options: per-state temperatures, a repeated
  // action that far-zone node changes do not end, optimistic initial values.
  for (int variant = 0; variant < 3; ++variant) {
  learning::TrainSetup s = shortRun(3, 30, 80);
  if (variant == 1) s.train.learn.boltzmann.schedule = "visits";
  if (variant == 2) {
    s.train.learn.repeat_scope = "vision_zone";
    s.train.learn.initial_q = 0.05;
  }
  const InProcess ref = inProcess(s, map);
  ASSERT_GT(ref.q.touched(), 100) << "the reference run should touch many entries";
  for (uint64_t order = 1; order <= 6; ++order) {
    GraphOptions o;
    o.order_seed = order;
    o.event_first = order % 2 == 1;  // both orders the simulator might publish in
    o.kick_prob = order >= 3 ? 0.01 : 0.0;
    o.lose_command_prob = order >= 5 ? 0.01 : 0.0;
    PolicyAgent agent(agentConfig(s), learning::QTable(vision::kNumVisionStates * sonar_states, 9, s.train.learn.initial_q),
                      sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "order " << order << ": the graph stalled";
    EXPECT_EQ(agent.counters().episodes, 30u);
    EXPECT_EQ(agent.counters().late_events, 0u);
    EXPECT_EQ(g.unexpectedCommands(), 0);
    EXPECT_EQ(differing(agent.table(), ref.q), 0)
        << "variant " << variant << " order " << order << " (kicks " << g.kicks() << ")";
    EXPECT_EQ(agent.counters().successes + agent.counters().collisions + agent.counters().timeouts, 30u);
  }
  }
}

TEST(PolicyAgent, LateEpisodeEventsAreRecoveredWithoutADoubleCommand) {
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  const learning::TrainSetup s = shortRun(3, 30, 80);
  long long late = 0;
  for (uint64_t order = 1; order <= 4; ++order) {
    GraphOptions o;
    o.order_seed = order;
    o.allow_late = true;
    o.event_first = false;
    PolicyAgent agent(agentConfig(s), learning::QTable(vision::kNumVisionStates * sonar_states, 9), sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "order " << order;
    EXPECT_EQ(g.unexpectedCommands(), 0) << "two commands for one control period";
    EXPECT_EQ(agent.counters().episodes, 30u);
    EXPECT_GT(agent.table().touched(), 0);
    late += static_cast<long long>(agent.counters().late_events);
  }
  EXPECT_GT(late, 0) << "the test should have produced late events";
}

namespace {
VisionInput vis(double t, int state, bool visible = true, double cx = 0.5) {
  VisionInput v;
  v.stamp = ros::Time(t);
  v.state = state;
  v.visible = visible;
  v.cx_norm = cx;
  return v;
}
SonarInput son(double t, int state) {
  SonarInput s;
  s.stamp = ros::Time(t);
  s.state = state;
  return s;
}
EpisodeInput ev(double t, uint32_t episode, sim::Outcome o) {
  EpisodeInput e;
  e.stamp = ros::Time(t);
  e.episode = episode;
  e.outcome = o;
  return e;
}
}  // namespace

TEST(PolicyAgent, ExecuteModeIsGreedyAndCarriesStamps) {
  const int sonar_states = 96 + 128;
  learning::QTable q(11 * sonar_states, 9);
  learning::StateSpace sp(11, sonar_states);
  q.set(sp.index(4, 10), 8, 0.9);   // centre_medium, far 10: forward
  q.set(sp.index(0, 10), 3, 0.5);   // left_small: turn left (St/Bw ... whatever is largest)
  q.set(sp.index(9, 200), 1, 0.7);  // lost_left, near: Bw/St
  AgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  PolicyAgent agent(c, q, sonar_states);
  auto one = [](const std::vector<AgentStep>& v) {
    EXPECT_EQ(v.size(), 1u);
    return v.empty() ? AgentStep() : v[0];
  };
  EXPECT_TRUE(agent.addSonar(son(1.0, 10)).empty());  // half a pair: nothing yet
  AgentStep st = one(agent.addVision(vis(1.0, 4)));
  EXPECT_EQ(st.role, AgentStep::Role::kDecide);
  EXPECT_EQ(st.action, 8);
  EXPECT_EQ(st.stamp, ros::Time(1.0));
  EXPECT_EQ(st.state, sp.index(4, 10));
  // The other order of halves.
  EXPECT_TRUE(agent.addVision(vis(1.2, 0, true, 0.1)).empty());
  st = one(agent.addSonar(son(1.2, 10)));
  EXPECT_EQ(st.action, 3);
  EXPECT_EQ(st.stamp, ros::Time(1.2));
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
  PolicyAgent again(c, q, sonar_states);
  for (double t : {1.0, 1.2, 1.4}) {
    again.addVision(vis(t, 4));
    again.addSonar(son(t, 10));
  }
  again.addVision(vis(1.6, 5));
  EXPECT_EQ(one(again.addSonar(son(1.6, 50))).action, a1);
  EXPECT_THROW(agent.addSonar(son(2.0, sonar_states)), std::out_of_range);
}

TEST(PolicyAgent, EpisodeBoundaryInEveryOrder) {
  // Terminal pair and first pair share the stamp 2.0; the event may come before, between or after
  // the halves of the first pair, and before or after either half of the terminal pair (but before
  // the terminal pair is complete).
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 8, 0.5);
  q.set(sp.index(9, 11), 0, 0.5);
  q.set(sp.index(10, 11), 2, 0.5);
  AgentConfig c;
  c.learn = false;
  c.vision.default_lost_side = "left";
  // Every order that keeps each topic's own order (1 before 3, 2 before 4) and brings the event
  // before the terminal pair is complete (before the later of 1 and 2).
  std::vector<int> order = {0, 1, 2, 3, 4};
  int tried = 0;
  do {
    auto pos = [&](int x) { return std::find(order.begin(), order.end(), x) - order.begin(); };
    if (pos(1) > pos(3) || pos(2) > pos(4) || pos(0) > std::max(pos(1), pos(2))) continue;
    ++tried;
    PolicyAgent agent(c, q, sonar_states);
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

TEST(PolicyAgent, ApproximatePairingForRealTime) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 8, 0.5);
  AgentConfig c;
  c.learn = false;
  c.sync_tolerance = 0.05;
  c.learning.repeat_until_change = false;
  PolicyAgent agent(c, q, sonar_states);
  EXPECT_TRUE(agent.addSonar(son(1.00, 10)).empty());
  EXPECT_TRUE(agent.addVision(vis(1.10, 4)).empty());  // 0.1 s apart: the sonar state is dropped
  const std::vector<AgentStep> st = agent.addSonar(son(1.12, 10));
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].action, 8);
  EXPECT_EQ(st[0].stamp, ros::Time(1.12));
  const std::vector<AgentStep> end = agent.addEpisode(ev(1.2, 0, sim::Outcome::Success));
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(end[0].role, AgentStep::Role::kTerminal);
  EXPECT_EQ(agent.counters().successes, 1u);
}

TEST(PolicyAgent, LearnModeRefusesTheTrainersOnlyOptions) {
  const int sonar_states = 96 + 128;
  for (int k = 0; k < 2; ++k) {
    AgentConfig c;
    c.learn = true;
    if (k == 0) c.learning.replay_episodes = 5;
    if (k == 1) c.learning.alpha_min = 0.05;
    try {
      PolicyAgent agent(c, learning::QTable(11 * sonar_states, 9), sonar_states);
      ADD_FAILURE() << "option " << k << " accepted in learn mode";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("constant alpha"), std::string::npos) << e.what();
    }
    c.learn = false;  // executing a table learned with them is fine
    EXPECT_NO_THROW(PolicyAgent(c, learning::QTable(11 * sonar_states, 9), sonar_states));
  }
}

// lambda > 0: nothing changes during the episode; at its end every decision moves towards its
// lambda-return (learning::applyLambdaReturns, as the in-process trainer does).
TEST(PolicyAgent, LearnModeWithLambdaAppliesTheReturnsAtTheEpisodesEnd) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  AgentConfig c;
  c.learn = true;
  c.learning.alpha = 0.5;
  c.learning.gamma = 0.9;
  c.learning.discount_per_period = false;
  c.learning.lambda = 0.5;
  c.learning.repeat_until_change = false;
  PolicyAgent agent(c, learning::QTable(11 * sonar_states, 9), sonar_states);
  agent.addVision(vis(1.0, 4));
  const int a0 = agent.addSonar(son(1.0, 10)).at(0).action;
  agent.addVision(vis(1.2, 5));
  const int a1 = agent.addSonar(son(1.2, 10)).at(0).action;
  EXPECT_EQ(agent.counters().updates, 1u);  // counted ...
  EXPECT_EQ(agent.table().touched(), 0);    // ... not applied yet
  agent.addEpisode(ev(1.4, 0, sim::Outcome::Success));
  agent.addVision(vis(1.4, 3));
  agent.addSonar(son(1.4, 10));
  // G1 = 1 (terminal); G0 = 0 + 0.9 ((1 - 0.5) Q(s1, a1) + 0.5 G1) = 0.45 with Q(s1, a1) = 0 before.
  EXPECT_DOUBLE_EQ(agent.table().q(sp.index(5, 10), a1), 0.5);
  EXPECT_DOUBLE_EQ(agent.table().q(sp.index(4, 10), a0), 0.5 * 0.45);
  EXPECT_EQ(agent.table().touched(), 2);
}

// timeout_terminal: a timeout ends the episode in a state of value 0 instead of bootstrapping.
TEST(PolicyAgent, TimeoutTerminalStopsTheBootstrapOfATimeout) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  for (const bool terminal : {false, true}) {
    AgentConfig c;
    c.learn = true;
    c.learning.alpha = 0.5;
    c.learning.gamma = 0.9;
    c.learning.discount_per_period = false;
    c.learning.repeat_until_change = false;
    c.learning.timeout_terminal = terminal;
    learning::QTable q(11 * sonar_states, 9);
    q.set(sp.index(5, 10), 8, 1.0);  // the state the timeout stops in has a value
    PolicyAgent agent(c, q, sonar_states);
    agent.addVision(vis(1.0, 4));
    const int a = agent.addSonar(son(1.0, 10)).at(0).action;
    agent.addEpisode(ev(1.2, 0, sim::Outcome::Timeout));
    agent.addVision(vis(1.2, 5));
    agent.addSonar(son(1.2, 10));
    EXPECT_DOUBLE_EQ(agent.table().q(sp.index(4, 10), a), terminal ? 0.0 : 0.5 * 0.9 * 1.0) << terminal;
  }
}

// reverse_actions false: the three backward moves are never commanded, even where they are best.
TEST(PolicyAgent, WithoutReverseActionsTheBackwardMovesAreNeverCommanded) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  learning::QTable q(11 * sonar_states, 9);
  q.set(sp.index(4, 10), 0, 0.9);  // Bw/Bw
  q.set(sp.index(4, 10), 6, 0.3);  // Fw/Bw, a turn in place: allowed
  AgentConfig c;
  c.learn = false;
  c.learning.repeat_until_change = false;
  c.learning.reverse_actions = false;
  PolicyAgent agent(c, q, sonar_states);
  agent.addVision(vis(1.0, 4));
  EXPECT_EQ(agent.addSonar(son(1.0, 10)).at(0).action, 6);
  c.learning.reverse_actions = true;
  PolicyAgent all(c, q, sonar_states);
  all.addVision(vis(1.0, 4));
  EXPECT_EQ(all.addSonar(son(1.0, 10)).at(0).action, 0);
}

TEST(PolicyAgent, LearnModeStopsAtMaxEpisodesAndUpdatesOnTheTerminalState) {
  const int sonar_states = 96 + 128;
  learning::StateSpace sp(11, sonar_states);
  AgentConfig c;
  c.learn = true;
  c.max_episodes = 1;
  c.learning.alpha = 0.5;
  c.learning.repeat_until_change = true;
  PolicyAgent agent(c, learning::QTable(11 * sonar_states, 9), sonar_states);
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
  EXPECT_DOUBLE_EQ(agent.table().q(sp.index(4, 10), a), 0.5);
  EXPECT_TRUE(agent.done());
  // Done: the next episode's first state gets no command.
  agent.addVision(vis(1.4, 4));
  const std::vector<AgentStep> idle = agent.addSonar(son(1.4, 10));
  ASSERT_EQ(idle.size(), 1u);
  EXPECT_EQ(idle[0].role, AgentStep::Role::kIdle);
}
