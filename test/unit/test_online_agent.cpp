// learning::OnlineAgent (the q_policy node's logic, no master): the lockstep graph is played in process
// (simulator, tracker and quantizer on the core objects, each topic a queue) and its messages are
// delivered to the agent in many different orders; the agent must learn exactly the table of
// learning::learn, answer repeated stamps without a second decision, recover from late episode
// events without ever sending two commands for one control period, and act greedily in execute mode;
// the real-time pairing's out-of-order rule, the camera stamp each step carries (the latency's start),
// and the restart of the pairing after the clock jumped back; a policy that is not a table runs
// through the same agent and through runEpisode.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <random>

#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/learning/online_agent.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/vision/blob_tracker.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning;

namespace {

const std::string kConfig = std::string(YAMABICO_SOURCE_DIR) + "/config";
const std::string kMap = kConfig + "/maps/default_12x8.map";

/** A table policy over @p map. */
std::unique_ptr<Policy> table(learning::QTable q, const sonar::KohonenMap& map) {
  return std::make_unique<TablePolicy>(std::move(q), map);
}
/** A table policy over a map of as many nodes as the table needs (its weights do not matter here). */
std::unique_ptr<Policy> table(learning::QTable q) {
  const int nodes = q.states() / vision::kNumVisionStates - sonar::kNearCodes;
  return table(std::move(q), sonar::KohonenMap(nodes, 1, sonar::Topology::kRectangular, sonar::kFrontSonars, 2.5));
}
const learning::QTable& tableOf(const OnlineAgent& agent) { return dynamic_cast<const TablePolicy&>(agent.policy()).table(); }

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

OnlineAgentConfig agentConfig(const learning::TrainSetup& s) {
  OnlineAgentConfig a;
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
  bool run(OnlineAgent& agent) {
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
    Stamp stamp;
  };

  Stamp stamp() const { return stampFromSeconds(1.0 + world_.time()); }

  void startEpisode() {
    sim::ScenarioGenerator gen(setup_.sim, streamSeed(static_cast<uint64_t>(setup_.train.seed), episode_, kStreamScenario));
    world_.reset(gen.next());
  }

  /** The sensors of the current world at the current stamp, through the tracker and the quantizer. */
  void publish() {
    const Stamp t = stamp();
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
  std::vector<AgentStep> deliverOne(OnlineAgent& agent) {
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
      const Stamp te = events_.front().stamp;
      const bool other_half_in = c == 0 ? sonar_delivered_at_(te) : obs_delivered_at_(te);
      const Stamp th = c == 0 ? obs_.front().stamp : sonar_.front().stamp;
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

  static void noteDelivered(std::map<Stamp, int>& m, const Stamp& t) {
    ++m[t];
    while (m.size() > 4) m.erase(m.begin());
  }
  bool obs_delivered_at_(const Stamp& t) const { return delivered_obs_.count(t) > 0; }
  bool sonar_delivered_at_(const Stamp& t) const { return delivered_sonar_.count(t) > 0; }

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
  std::map<Stamp, int> delivered_obs_, delivered_sonar_;
  bool tracker_reset_pending_ = false, tracker_reset_after_ = false;
  bool waiting_ = false;
  Stamp last_sent_;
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

TEST(OnlineAgent, EveryArrivalOrderLearnsTheInProcessTable) {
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
    OnlineAgent agent(agentConfig(s), table(learning::QTable(vision::kNumVisionStates * sonar_states, 9, s.train.learn.initial_q), map),
                      sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "order " << order << ": the graph stalled";
    EXPECT_EQ(agent.log().episodes(), 30);
    EXPECT_EQ(agent.counters().late_events, 0u);
    EXPECT_EQ(g.unexpectedCommands(), 0);
    EXPECT_EQ(differing(tableOf(agent), ref.q), 0)
        << "variant " << variant << " order " << order << " (kicks " << g.kicks() << ")";
    EXPECT_EQ(agent.log().successes() + agent.log().collisions() + agent.log().timeouts(), 30);
  }
  }
}

TEST(OnlineAgent, LateEpisodeEventsAreRecoveredWithoutADoubleCommand) {
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  const learning::TrainSetup s = shortRun(3, 30, 80);
  long long late = 0;
  for (uint64_t order = 1; order <= 4; ++order) {
    GraphOptions o;
    o.order_seed = order;
    o.allow_late = true;
    o.event_first = false;
    OnlineAgent agent(agentConfig(s), table(learning::QTable(vision::kNumVisionStates * sonar_states, 9), map), sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "order " << order;
    EXPECT_EQ(g.unexpectedCommands(), 0) << "two commands for one control period";
    EXPECT_EQ(agent.log().episodes(), 30);
    EXPECT_GT(tableOf(agent).touched(), 0);
    late += static_cast<long long>(agent.counters().late_events);
  }
  EXPECT_GT(late, 0) << "the test should have produced late events";
}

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
TEST(OnlineAgent, LearnModeWithReplayAndSampleAverageRatesLearnsTheInProcessTable) {
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  for (int variant = 0; variant < 2; ++variant) {
    learning::TrainSetup s = shortRun(5, 20, 80);
    s.train.learn.lambda = 0.0;  // one-step updates online, then the replay passes at each episode's end
    if (variant == 0) s.train.learn.replay_episodes = 3;
    if (variant == 1) s.train.learn.alpha_min = 0.05;
    const InProcess ref = inProcess(s, map);
    ASSERT_GT(ref.q.touched(), 50);
    GraphOptions o;
    o.order_seed = 7 + variant;
    OnlineAgent agent(agentConfig(s), table(learning::QTable(vision::kNumVisionStates * sonar_states, 9), map), sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "variant " << variant << ": the graph stalled";
    EXPECT_EQ(agent.log().episodes(), 20);
    EXPECT_EQ(differing(tableOf(agent), ref.q), 0) << "variant " << variant;
  }
}

// lambda > 0: nothing changes during the episode; at its end every decision moves towards its
// lambda-return (learning::applyLambdaReturns, as the in-process trainer does).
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

// --- a policy that is not a table -------------------------------------------------------------------------

namespace {

/**
 * A test double of the policy interface: a hand-written rule over the vision state (turn towards the
 * target, drive when it is centred, spin at random when it is lost) that records every transition it is
 * given to learn from, and every episode end.
 */
class RecordingPolicy : public Policy {
 public:
  explicit RecordingPolicy(const sonar::KohonenMap& map) : map_(map) {}
  struct Controller : learning::Controller {
    int act(const Observation& obs, std::mt19937_64& rng) override {
      if (obs.vision >= vision::kNumSeenStates) return std::bernoulli_distribution(0.5)(rng) ? 2 : 6;
      const int position = obs.vision / 3;  // 0 left, 1 centre, 2 right
      return position == 0 ? 5 : position == 2 ? 7 : 8;
    }
  };
  std::string kind() const override { return "recording"; }
  void configure(const LearnConfig&) override {}
  void checkFits(const StateSpace&) const override {}
  std::unique_ptr<learning::Controller> controller(const ActingMode&) const override {
    return std::make_unique<Controller>();
  }
  void learn(const Transition& tr) override { learned.push_back(tr); }
  void endEpisode(const std::vector<Transition>& episode) override { episode_ends.push_back(episode.size()); }
  void retractLast() override { learned.pop_back(); }
  void actionValues(const Observation&, double* values) const override {
    for (int a = 0; a < kNumActions; ++a) values[a] = 0.0;
  }
  unsigned actionMask() const override { return (1u << kNumActions) - 1u; }
  const sonar::KohonenMap& map() const override { return map_; }
  void save(const std::string&, const std::string&, const std::string&) const override {}
  std::string describe() const override { return "{\"kind\": \"recording\"}"; }

  std::vector<Transition> learned;
  std::vector<size_t> episode_ends;

 private:
  sonar::KohonenMap map_;
};

bool sameTransitions(const std::vector<Transition>& a, const std::vector<Transition>& b, std::string& why) {
  if (a.size() != b.size()) {
    why = std::to_string(a.size()) + " against " + std::to_string(b.size()) + " transitions";
    return false;
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const Transition& x = a[i];
    const Transition& y = b[i];
    if (x.state != y.state || x.action != y.action || x.reward != y.reward || x.next_state != y.next_state ||
        x.terminal != y.terminal || x.periods != y.periods) {
      why = "transition " + std::to_string(i) + " differs";
      return false;
    }
  }
  return true;
}

}  // namespace

TEST(OnlineAgent, APolicyThatIsNotATableLearnsTheSameThroughRunEpisodeAndThroughTheAgent) {
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  learning::TrainSetup s = shortRun(2, 12, 120);
  // In process: the trainer's loop (runEpisode) on the double.
  RecordingPolicy in_process(map);
  const Perception prototype(s.tracker, sonar::SonarQuantizer(map, s.quantizer));
  EpisodeLog log(s.train.window, s.train.target_success);
  TrainSummary summary;
  learn(s, prototype, in_process, log, summary);
  ASSERT_EQ(log.episodes(), 12);
  ASSERT_EQ(in_process.episode_ends.size(), 12u);
  ASSERT_GT(in_process.learned.size(), 12u);
  long long successes = 0;
  for (const Transition& tr : in_process.learned) successes += tr.terminal && tr.reward > 0.5;
  EXPECT_EQ(successes, log.successes()) << "every success is a terminal transition with the reward";
  // Through the agent, in two arrival orders: the same transitions, in the same order.
  for (uint64_t order = 1; order <= 2; ++order) {
    GraphOptions o;
    o.order_seed = order;
    o.event_first = order == 1;
    auto policy = std::make_unique<RecordingPolicy>(map);
    RecordingPolicy* seen = policy.get();
    OnlineAgent agent(agentConfig(s), std::move(policy), sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent)) << "order " << order;
    EXPECT_EQ(agent.log().episodes(), 12);
    std::string why;
    EXPECT_TRUE(sameTransitions(seen->learned, in_process.learned, why)) << "order " << order << ": " << why;
    EXPECT_EQ(seen->episode_ends, in_process.episode_ends);
    for (size_t e = 0; e < log.curve().size(); ++e) {
      EXPECT_EQ(agent.log().curve()[e].outcome, log.curve()[e].outcome) << "episode " << e;
      EXPECT_EQ(agent.log().curve()[e].decisions, log.curve()[e].decisions) << "episode " << e;
    }
  }
}
