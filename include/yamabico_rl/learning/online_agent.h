#pragma once
/**
 * @file online_agent.h
 * @brief The q_policy node's logic on plain values, ROS-free: it pairs the vision and sonar states that the
 * node graph pushes (in any order consistent with each topic's own), orders them with the episode events,
 * and runs the same DecisionLoop as learning::runEpisode on the same Policy, so that learning through the
 * lockstep graph gives the in-process trainer's policy (test/unit/test_online_agent.cpp,
 * test/ros/train_equivalence.test). Stamps are integer nanoseconds (Stamp); the node converts.
 *
 * Pairing and ordering (sync_tolerance = 0, the simulator and lockstep): observations and sonar states are
 * paired by identical stamps, the k-th of each with a given stamp together (each topic arrives in order). In
 * lockstep the simulator publishes, for the control period that ends an episode at stamp t: the episode
 * event, the terminal sensors (sonar and camera, stamp t), then the first sensors of the next episode (stamp
 * t again); the states come one hop later than the event (through the tracker and the quantizer). So the
 * k-th pair at a stamp with an episode event is: k = 0 the terminal state (the decision in progress ends with
 * the outcome's reward, no command), k = 1 the first state of the next episode (the lost-side memory is reset
 * first, then a new decision); at a stamp without an event: k = 0 the next state, k >= 1 a repetition (the
 * simulator's idle republication, "kick"), answered by the last command (the node re-sends it when the robot
 * waits). Pairs are released in stamp order whatever order their halves and the event arrive in. An event
 * that arrives after its terminal state was already answered as an ordinary state is a "late episode
 * event": that step is rewound (DecisionLoop::rewind, Policy::retractLast) and redone as terminal, and the
 * command already sent is taken as the first decision of the next episode (counted; the run is then no
 * longer step-for-step the in-process trainer's).
 *
 * With sync_tolerance > 0 (real time, hardware) a pair is the newest observation and sonar state within that
 * many seconds of each other (a half older than the last one of its topic is out of order, dropped), and an
 * episode event applies on arrival to the last state.
 *
 * The lost-side memory (vision states lost_left / lost_right) is kept here with vision::VisionState, fed
 * with the tracker's visible flag and centroid and reset exactly at the episode boundary above (the tracker
 * resets its own when the event reaches it, which may be before or after the terminal image). Seen states
 * (0..8) are the tracker's. Disagreements with the tracker's lost side are counted.
 */
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "yamabico_rl/learning/decision_loop.h"
#include "yamabico_rl/learning/episode_log.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/sonar/som_config.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace learning {

/** @brief A message stamp [ns]; 0: none. */
using Stamp = int64_t;
/** @brief Seconds to a Stamp. */
inline Stamp stampFromSeconds(double s) { return static_cast<Stamp>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
/** @brief A Stamp difference in seconds. */
inline double stampSeconds(Stamp d) { return static_cast<double>(d) * 1e-9; }

/** @brief The tracker's output, as the agent needs it. */
struct VisionInput {
  Stamp stamp = 0;
  bool visible = false;
  double cx_norm = 0.0;  //!< [-] centroid x / image width (visible only)
  double size_measure = 0.0;
  int state = 0;         //!< the tracker's vision state 0..10
  /** @brief The tracker's other measures (box, area, centre y), which a deep policy reads; visible, cx_norm and
   *  size_measure above are authoritative. */
  vision::Detection detection;
};

/** @brief The quantizer's output, as the agent needs it. */
struct SonarInput {
  Stamp stamp = 0;
  int state = 0;        //!< sonar state 0..state_count-1
  int zone = 0;         //!< 0 far, 1 near (yamabico_rl/SonarState FAR, NEAR)
  /** @brief [m] the 7 front ranges (a deep policy reads them); NaN: a reading that was not valid, or none given. */
  std::array<double, sonar::kFrontSonars> front_ranges{{NAN, NAN, NAN, NAN, NAN, NAN, NAN}};
};

/** @brief An episode end (simulator event or a hardware reward source). */
struct EpisodeInput {
  Stamp stamp = 0;               //!< stamp of the terminal observation
  uint32_t episode = 0;          //!< index of the episode that ended
  sim::Outcome outcome = sim::Outcome::None;
  int steps = 0;                 //!< control periods of the episode (for the learning curve; 0: unknown)
  double start_distance = 0.0;   //!< [m] start robot centre to target centre (for the learning curve)
};

/** @brief What the agent did with one released state. */
struct AgentStep {
  enum class Role {
    kDecide,     //!< a new decision: send `action`
    kHold,       //!< repeat_until_change: the held action, send `action` again
    kTerminal,   //!< the episode's terminal state: learning update, no command
    kRepeat,     //!< the same stamp again (idle republication): re-send the last command if the robot waits
    kIdle        //!< done (max_episodes / target reached) or recovering: nothing to send
  };
  Role role = Role::kIdle;
  Stamp stamp = 0;
  Stamp vision_stamp = 0;  //!< stamp of the observation (camera frame) of the released pair
  int action = -1;         //!< command (kDecide, kHold, kRepeat)
  int state = 0;           //!< combined state
  int vision = 0;          //!< vision state used (lost side from the agent's memory)
  int sonar = 0;
  int sonar_zone = 0;
  int periods = 0;         //!< control periods of the current decision so far
  double temperature = 0;  //!< the exploration of this decision (Controller::exploration; 0: greedy)
  uint32_t episode = 0;    //!< episode in progress (for kTerminal: the one that ended)
  sim::Outcome outcome = sim::Outcome::None;  //!< kTerminal
};

/** @brief "decide", "hold", "terminal", "repeat", "idle". */
const char* roleName(AgentStep::Role r);

/** @brief The agent's fixed settings. */
struct OnlineAgentConfig {
  bool learn = false;                   //!< learning (the policy's exploration and learn()) or executing
  uint64_t seed = 1;                    //!< base seed of the per-episode random streams
  LearnConfig learning;                 //!< the decision structure, rewards, the policy's learning and exploration
  double execute_temperature = 0.0;     //!< execute mode: 0 greedy, > 0 Boltzmann sampling
  long long max_episodes = 0;           //!< learn mode: done after this many episodes (0: never)
  int window = 100;                     //!< episodes in the moving success window
  double target_success = 1.0;          //!< learn mode: done when a full window's success rate exceeds this (>= 1: never)
  double sync_tolerance = 0.0;          //!< [s] see the file comment
  vision::VisionStateConfig vision;     //!< the lost-side memory's default side
};

/** @brief Counters for monitoring (the episode outcomes are in log()). */
struct AgentCounters {
  uint64_t states = 0, decisions = 0, updates = 0, repeats = 0;
  uint64_t events = 0;               //!< episode events received
  uint64_t late_events = 0;          //!< events that came after their terminal state was answered
  uint64_t stale_messages = 0;       //!< halves older than the released stamp, or never completed
  uint64_t out_of_order = 0;         //!< real-time pairing: a half older than the last one of its topic (dropped)
  uint64_t clock_jumps = 0;          //!< restarts of the pairing after the clock jumped back
  uint64_t lost_side_disagreements = 0;  //!< tracker's lost side differs from the agent's
};

/**
 * @brief Pairs, orders and acts (see the file comment). Deterministic: the same inputs in any order
 * consistent with each topic's own order give the same steps and the same policy.
 */
class OnlineAgent {
 public:
  /**
   * @param policy the policy that decides (and learns in learn mode), owned from now on; configured here
   *        with config.learning
   * @param sonar_states the quantizer's state count (map nodes + 128)
   * @throws std::invalid_argument when the policy does not fit the state space, ParamError on a bad config
   */
  OnlineAgent(const OnlineAgentConfig& config, std::unique_ptr<Policy> policy, int sonar_states);

  /** @brief Feed one message; returns the steps it released (usually 0 or 1). */
  std::vector<AgentStep> addVision(const VisionInput& v);
  std::vector<AgentStep> addSonar(const SonarInput& s);
  std::vector<AgentStep> addEpisode(const EpisodeInput& e);

  /**
   * @brief The clock jumped back (a restarted simulator's /clock): forgets every pending half, event and the
   * decision in progress (no update), resets the lost-side memory; the messages of the new time line then
   * pair as from the start. Counted in clock_jumps.
   */
  void restartPairing();
  /** @brief Stamp of the last released pair (0 before the first). */
  Stamp lastReleasedStamp() const { return any_released_ ? released_stamp_ : 0; }

  const Policy& policy() const { return *policy_; }
  const AgentCounters& counters() const { return counters_; }
  const StateSpace& space() const { return space_; }
  /** @brief The episodes finished so far: success window, stop rule, outcome counts, the learning curve. */
  const EpisodeLog& log() const { return log_; }
  /** @brief Success rate over the last `window` finished episodes (resets excluded). */
  double windowSuccess() const { return log_.windowSuccess(); }
  int windowSize() const { return log_.windowSize(); }
  /** @brief Learn mode: max_episodes reached or the target success rate exceeded. */
  bool done() const { return done_; }
  /** @brief Index of the episode in progress. */
  uint32_t episode() const { return episode_; }
  /** @brief True when the policy changed since the last call to clearDirty(). */
  bool dirty() const { return dirty_; }
  void clearDirty() { dirty_ = false; }
  /** @brief The values the last decision chose from, when its controller has them (Controller::lastValues). */
  bool lastActionValues(double* values) const { return controller_ && controller_->lastValues(values); }
  /** @brief The exploration of the last decision (learn) or execute_temperature. */
  double scheduledTemperature() const { return temperature_; }
  /** @brief Per-episode outcomes so far (sim::Outcome as int). */
  std::vector<int> outcomes() const;

 private:
  struct Slot {
    std::vector<VisionInput> vision;
    std::vector<SonarInput> sonar;
    size_t released = 0;
  };
  /** What answering an ordinary state changed, so that a late event can undo it. */
  struct Undo {
    bool valid = false;
    DecisionLoop::Mark mark;  //!< the loop before
    bool learned = false;     //!< the policy learned from the step's transition
    int state = 0;            //!< the combined state that was processed
    int sent = -1;            //!< the command that was sent
  };

  void pump(std::vector<AgentStep>& out);
  void release(Stamp t, size_t k, const VisionInput& v, const SonarInput& s, std::vector<AgentStep>& out);
  void lateEvent(const EpisodeInput& e, std::vector<AgentStep>& out);
  int visionState(const VisionInput& v);
  AgentStep makeStep(AgentStep::Role role, Stamp t, int state, int vision, const SonarInput& s) const;
  /** @brief The observation of a released pair: the step's states, the inputs' measures (current_*). */
  Observation observation(const AgentStep& step) const;

  void ordinary(AgentStep& step);
  void terminal(AgentStep& step, const EpisodeInput& e);
  void first(AgentStep& step);
  void decide(AgentStep& step, const DecisionLoop::Step& st);
  void startEpisode();
  void finishEpisode(const EpisodeInput& e);
  void onTransition(const Transition& tr);

  OnlineAgentConfig c_;
  std::unique_ptr<Policy> policy_;
  StateSpace space_;
  vision::VisionState memory_;
  DecisionLoop loop_;
  EpisodeLog log_;

  // exact pairing
  std::map<Stamp, Slot> slots_;
  std::map<Stamp, EpisodeInput> events_;
  bool any_released_ = false;
  Stamp released_stamp_ = 0;
  size_t released_at_stamp_ = 0;
  VisionInput released_vision_[2];  //!< the first two pairs released at released_stamp_
  SonarInput released_sonar_[2];
  bool released_as_ordinary_ = false;  //!< pair 0 at released_stamp_ was answered as an ordinary state
  // approximate pairing
  std::deque<VisionInput> pending_vision_;
  std::deque<SonarInput> pending_sonar_;
  bool approx_end_pending_ = false;
  Stamp newest_vision_ = 0, newest_sonar_ = 0;  //!< approximate pairing: the newest half of each topic so far

  Undo undo_;
  bool learned_ = false;      //!< the last transition went to the policy's learn()
  bool recovering_ = false;   //!< late event: the command already sent is the next episode's first decision
  int recover_action_ = -1;
  VisionInput current_vision_;  //!< the halves of the pair being answered (observation())
  SonarInput current_sonar_;
  int last_state_ = -1;
  int last_vision_ = 0;
  SonarInput last_sonar_;

  uint32_t episode_ = 0;
  bool episode_started_ = false;
  std::mt19937_64 rng_;
  double temperature_ = 0.0;
  std::unique_ptr<Controller> controller_;
  int last_action_ = -1;
  long long decisions_at_episode_start_ = 0;
  double exploration_sum_ = 0.0;  //!< this episode's Controller::exploration() per completed decision
  long long exploration_n_ = 0;

  bool done_ = false;
  bool dirty_ = false;
  AgentCounters counters_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace learning
}  // namespace yamabico_rl
