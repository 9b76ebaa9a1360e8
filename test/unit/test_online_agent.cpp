// learning::OnlineAgent (the q_policy node's logic, no master) fed by the lockstep graph played in process
// (played_graph.h), its messages delivered in many different orders: the agent must learn exactly the
// policy of learning::learn, with the trainer's options too, and recover from late episode events without
// ever sending two commands for one control period; a policy that is not a table runs through the same
// agent and through runEpisode; a deep policy (a network over the tracker's measures and the front ranges)
// acts through the agent as through runEpisode.
#include "played_graph.h"
#include "yamabico_rl/learning/deep/deep_policy.h"

using namespace yamabico_rl;
using namespace yamabico_rl::learning;
using namespace yamabico_rl::test_graph;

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


TEST(OnlineAgent, ADeepPolicyActsThroughTheAgentAsThroughRunEpisode) {
  namespace deep = learning::deep;
  const sonar::KohonenMap map = sonar::loadSomMap(kMap);
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  learning::TrainSetup s = shortRun(3, 6, 80);
  // A network of random weights over the default observation (history, the tracker's measures, the ranges).
  deep::DeepSetup ds;
  ds.sim = s.sim;
  ds.tracker = s.tracker;
  ds.quantizer = s.quantizer;
  ds.deep.network.hidden = "16";
  ds.deep.check();
  const deep::DeepPerception perception(ds.sim, ds.tracker, ds.deep.observation, deep::decisionLimit(ds.sim, ds.deep.dqn));
  deep::DeepModel model;
  model.layout = perception.layout();
  std::mt19937_64 wrng(5);
  std::uniform_real_distribution<float> u(-0.6f, 0.6f);
  int in = model.layout.size();
  for (int out : {16, 9}) {
    deep::DenseLayer l;
    l.in = in;
    l.out = out;
    for (int k = 0; k < in * out; ++k) l.w.push_back(u(wrng));
    for (int k = 0; k < out; ++k) l.b.push_back(u(wrng));
    if (out == 9) {
      model.net.head = l;
    } else {
      model.net.hidden.push_back(l);
    }
    in = out;
  }
  model.config_yaml = deep::deepSetupToYaml(ds);
  s.train.learn = deep::deepDecisionConfig(ds.deep.dqn);
  // In process: the scenarios the played simulator draws, through runEpisode.
  const deep::DeepPolicy reference(model, map);
  sim::World world(s.sim);
  Perception p(s.tracker, sonar::SonarQuantizer(map, s.quantizer));
  std::vector<learning::EpisodeResult> in_process;
  for (uint64_t e = 0; e < 6; ++e) {
    sim::ScenarioGenerator gen(s.sim, streamSeed(static_cast<uint64_t>(s.train.seed), e, kStreamScenario));
    const auto c = reference.controller(ActingMode());
    std::mt19937_64 rng(streamSeed(static_cast<uint64_t>(s.train.seed), e, kStreamEvaluation));
    in_process.push_back(runEpisode(world, p, gen.next(), *c, rng, s.train.learn));
  }
  // Through the agent, in execute mode, two arrival orders.
  for (uint64_t order = 1; order <= 2; ++order) {
    GraphOptions o;
    o.order_seed = order;
    o.event_first = order == 1;
    OnlineAgentConfig ac = agentConfig(s);
    ac.learn = false;
    OnlineAgent agent(ac, std::make_unique<deep::DeepPolicy>(model, map), sonar_states);
    PlayedGraph g(s, map, o);
    ASSERT_TRUE(g.run(agent, 6)) << "order " << order;
    ASSERT_EQ(agent.log().episodes(), 6);
    EXPECT_EQ(g.unexpectedCommands(), 0);
    for (size_t e = 0; e < in_process.size(); ++e) {
      EXPECT_EQ(agent.log().curve()[e].outcome, static_cast<int>(in_process[e].outcome)) << "order " << order << " episode " << e;
      EXPECT_EQ(agent.log().curve()[e].decisions, in_process[e].decisions) << "order " << order << " episode " << e;
    }
    double q[kNumActions];
    EXPECT_TRUE(agent.lastActionValues(q)) << "the network's values of its last decision, for q_policy/status";
  }
  // Learn mode is refused: a deep policy is trained offline.
  OnlineAgentConfig learn = agentConfig(s);
  EXPECT_THROW(OnlineAgent(learn, std::make_unique<deep::DeepPolicy>(model, map), sonar_states), std::invalid_argument);
}
