#pragma once
// The lockstep graph played in process for the tests of learning::OnlineAgent: yamabico_sim (lockstep, auto
// reset), target_tracker and sonar_quantizer on the core objects, the topics between them and the agent as
// queues delivered in a seeded random order; and the in-process trainer's result to compare with.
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

namespace yamabico_rl {
namespace test_graph {

using namespace yamabico_rl::learning;


inline const std::string kConfig = std::string(YAMABICO_SOURCE_DIR) + "/config";
inline const std::string kMap = kConfig + "/maps/default_12x8.map";

/** A table policy over @p map. */
inline std::unique_ptr<Policy> table(learning::QTable q, const sonar::KohonenMap& map) {
  return std::make_unique<TablePolicy>(std::move(q), map);
}
/** A table policy over a map of as many nodes as the table needs (its weights do not matter here). */
inline std::unique_ptr<Policy> table(learning::QTable q) {
  const int nodes = q.states() / vision::kNumVisionStates - sonar::kNearCodes;
  return table(std::move(q), sonar::KohonenMap(nodes, 1, sonar::Topology::kRectangular, sonar::kFrontSonars, 2.5));
}
inline const learning::QTable& tableOf(const OnlineAgent& agent) { return dynamic_cast<const TablePolicy&>(agent.policy()).table(); }

inline learning::TrainSetup shortRun(int seed, long long episodes, int max_steps) {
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

inline OnlineAgentConfig agentConfig(const learning::TrainSetup& s) {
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

  /** Runs until the agent is done (or @p episodes ended, when > 0); returns false if the graph stalled. */
  bool run(OnlineAgent& agent, long long episodes = 0) {
    startEpisode();
    publish();
    long long guard = 0;
    auto over = [&] { return agent.done() || (episodes > 0 && agent.log().episodes() >= episodes); };
    while (!over() && ++guard < 10000000) {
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
    return over();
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
    for (int i = 0; i < sonar::kFrontSonars; ++i) {
      s.front_ranges[static_cast<size_t>(i)] = ranges[static_cast<size_t>(setup_.quantizer.first_sonar + i)];
    }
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
    v.detection = d;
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

inline InProcess inProcess(const learning::TrainSetup& s, const sonar::KohonenMap& map) {
  InProcess r;
  r.q = learning::QTable(vision::kNumVisionStates * (map.nodeCount() + sonar::kNearCodes), learning::kNumActions,
                         s.train.learn.initial_q);
  std::vector<learning::CurvePoint> curve;
  learning::learn(s, map, r.q, curve, r.summary);
  return r;
}

inline long long differing(const learning::QTable& a, const learning::QTable& b) {
  long long n = 0;
  for (size_t i = 0; i < a.values().size(); ++i) n += a.values()[i] != b.values()[i];
  return n;
}


}  // namespace test_graph
}  // namespace yamabico_rl
