#pragma once
/**
 * @file policy_ros.h
 * @brief Node `q_policy`: combines the vision state (target_tracker) and the sonar state
 * (sonar_quantizer) into one of 2464 states and drives the wheels by a Q table, greedy (execute)
 * or learning (Boltzmann + the one-step Q update online, or with learning/lambda > 0 the
 * lambda-returns at each episode's end), with exactly the decision structure of
 * learning::runEpisode, so that learning through the lockstep graph gives the same Q table as
 * learning::learn in one process (test/ros/test_equivalence.cpp).
 *
 * Two classes: PolicyAgent, the node's logic on plain values (no topics, no master: unit-tested
 * with every arrival order), and PolicyRos, the thin ROS face (parameters, topics, saving,
 * monitoring, diagnostics).
 *
 * Topics (relative, remap as needed):
 *  - in  `target/observation` (yamabico_rl/TargetObservation) and `sonar/state`
 *    (yamabico_rl/SonarState): paired by header stamp (below)
 *  - in  `episode` (yamabico_rl/EpisodeEvent): the end of an episode, its outcome (the reward) and
 *    the stamp of its terminal observation. The simulator publishes it; on hardware any node that
 *    decides success (a bumper, an operator's button, a detector) can publish the same message on
 *    this topic (remap `episode`), with the stamp of the sensor data at which the outcome happened.
 *  - out `wheel_cmd` (yamabico_rl/WheelCommand), header stamp = the state's stamp (latency = now - stamp)
 *  - out `q_policy/status` (yamabico_rl/PolicyStatus) and `q_policy/marker`
 *    (visualization_msgs/Marker, a text above base_link), one per state
 *  - out `/diagnostics`: state rate, latency (camera stamp -> wheel command, p50 / p99 over the
 *    last latency_window commands, wall clock, real time only), episodes, success rate, ordering
 *    anomalies, deadline accounting
 *
 * Real time (sync_tolerance > 0) deadline accounting: a fresh (paired) state is due every
 * control_period of wall time; on each period with none for 1.5 control periods the node counts a
 * missed period and either stops the wheels (on_missing_state stop, the default: a 0/0 command
 * stamped now) or re-sends the last command (hold, at most max_hold_periods in a row, then stop).
 * Lockstep (sync_tolerance = 0) has no deadline: the simulator waits for the command.
 *
 * Faults: with real-time pairing, a half older than the last one of its topic is out of order, and
 * one older than max_state_age by the node's clock is stale: both dropped (counted); with exact pairing, a half older than the released stamp is stale (dropped,
 * counted). On simulated time, /clock going back by more than clock_jump_threshold (a restarted
 * simulator; the node looks at each message and every second) restarts the pairing: the episode in
 * progress is abandoned without an update and the new time line pairs as from the start (counted,
 * warned). Messages of the new time line that come before the node sees the jump are stale.
 *
 * Pairing and ordering (sync_tolerance = 0, the simulator and lockstep): observations and sonar
 * states are paired by identical stamps, the k-th of each with a given stamp together (each topic
 * arrives in order). In lockstep the simulator publishes, for the control period that ends an
 * episode at stamp t: the episode event, the terminal sensors (sonar and camera, stamp t), then the
 * first sensors of the next episode (stamp t again); the states come one hop later than the event
 * (through the tracker and the quantizer). (A simulator that publishes no terminal camera image
 * leaves the terminal pair without its observation: the next episode's first state is then only
 * complete with the simulator's idle republication, a lockstep_kick later.) So the k-th pair at a
 * stamp with an episode event is: k = 0 the
 * terminal state (Q update with the outcome's reward, no command), k = 1 the first state of the
 * next episode (the lost-side memory is reset first, then a new decision); at a stamp without an
 * event: k = 0 the next state, k >= 1 a repetition (the simulator's idle republication, "kick"),
 * answered by re-sending the last command when resend_after seconds passed since it was sent.
 * Pairs are released in stamp order whatever order their halves and the event arrive in; an event
 * that arrives after its terminal state was already answered as an ordinary state is detected
 * ("late episode event"): the last Q update is undone and redone with the outcome, and the command
 * already sent is taken as the first decision of the next episode (counted in the diagnostics; the
 * run is then no longer step-for-step identical to the in-process trainer).
 * With sync_tolerance > 0 (real time, hardware) a pair is the newest observation and sonar state
 * within that many seconds of each other, and an episode event applies on arrival to the last state.
 *
 * The lost-side memory (vision states lost_left / lost_right) is kept by the node itself with
 * vision::VisionState, fed with the tracker's visible flag and centroid and reset exactly at the
 * episode boundary above: the tracker resets its own memory when the event reaches it, which may be
 * before or after the terminal image. Seen states (0..8) are the tracker's. Disagreements with the
 * tracker's lost side are counted in the diagnostics.
 *
 * Private parameters: config/policy.yaml (the node's own, PolicyRosConfig) and the trainer's
 * (config/train.yaml, learning::TrainConfig: seed, max_episodes, window, target_success, lem/enabled,
 * workers, learning/...; the others are accepted and unused). With a policy that records its
 * training configuration, its learning/... values are the defaults.
 */
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/learning/episode.h"
#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/sonar/kohonen_map.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {

namespace names {
constexpr const char* kPolicyStatus = "q_policy/status";  //!< yamabico_rl/PolicyStatus
constexpr const char* kPolicyMarker = "q_policy/marker";  //!< visualization_msgs/Marker (text)
}  // namespace names

/** @brief Visitor adapter: passes `long long` fields as int64_t (what ros_params::Reader reads). */
template <class V>
class LongLongAsInt64 {
 public:
  explicit LongLongAsInt64(V& inner) : inner_(inner) {}
  template <class T>
  void operator()(const std::string& name, T& value, double min, double max, const char* doc) {
    inner_(name, value, min, max, doc);
  }
  void operator()(const std::string& name, long long& value, double min, double max, const char* doc) {
    int64_t v = static_cast<int64_t>(value);
    inner_(name, v, min, max, doc);
    value = static_cast<long long>(v);
  }

 private:
  V& inner_;
};

/** @brief learning::TrainConfig as ROS parameters (its long long fields through LongLongAsInt64). */
struct TrainParams {
  learning::TrainConfig& train;
  template <class V>
  void visit(V& v) {
    LongLongAsInt64<V> a(v);
    train.visit(a);
  }
};

/** @brief The node's own parameters (config/policy.yaml documents each). */
struct PolicyRosConfig {
  std::string mode = "execute";    //!< execute (greedy) or learn (Boltzmann + Q update)
  std::string policy;              //!< policy directory to load; empty: an all-zero table (learn mode)
  std::string map_file;            //!< the quantizer's Kohonen map: required without a policy, else must equal the policy's
  std::string save_dir;            //!< learn mode: the policy directory the table is saved to (required)
  double save_period = 60.0;       //!< [s] wall time between periodic saves; 0: only when done and at shutdown
  std::string tracker_config;      //!< tracker.yaml of the running tracker (its default_lost_side); empty: the policy's record
  std::string config_dir;          //!< sim.yaml, quantizer.yaml, som.yaml recorded in a saved policy (learn from zero)
  double execute_temperature = 0;  //!< execute mode: 0 greedy (ties broken at random), > 0 Boltzmann sampling
  double sync_tolerance = 0.0;     //!< [s] 0: pair by identical stamps; > 0: nearest within this (real time)
  double resend_after = 0.5;       //!< [s] wall time after which a repeated stamp re-sends the last command
  bool shutdown_when_done = true;  //!< learn mode: save and shut down at max_episodes or the target success rate
  double min_rate = 1.0;           //!< [Hz] state rate below this is a diagnostics warning
  double max_rate = 10000.0;       //!< [Hz] state rate above this is a diagnostics warning
  double marker_height = 0.8;      //!< [m] height of the rviz text above base_link
  double control_period = 0.2;     //!< [s] wall; real time (sync_tolerance > 0): a fresh state is due every period (0: no deadline accounting)
  std::string on_missing_state = "stop";  //!< real time: a period without a fresh state: stop (wheels 0/0) or hold (re-send the last command)
  int max_hold_periods = 5;        //!< hold: stop anyway after this many missed periods in a row (0: hold forever)
  int latency_window = 1000;       //!< commands over which the latency percentiles are taken
  double max_state_age = 1.0;      //!< [s] real-time pairing: a half older than this by the node's clock is stale, dropped (0: any age)
  double clock_jump_threshold = 0.0;  //!< [s] simulated time: /clock going back by more than this is a jump back (restart)

  template <class V>
  void visit(V& v) {
    v("mode", mode, 0, 0, "execute (greedy) or learn (Boltzmann + Q update)");
    v("policy", policy, 0, 0, "policy directory to load; empty: start from zero (learn)");
    v("map_file", map_file, 0, 0, "the quantizer's Kohonen map (required without a policy)");
    v("save_dir", save_dir, 0, 0, "learn mode: policy directory to save to");
    v("save_period", save_period, 0.0, 1e7, "[s] between periodic saves (0: when done and at shutdown)");
    v("tracker_config", tracker_config, 0, 0, "tracker.yaml of the running tracker (default_lost_side)");
    v("config_dir", config_dir, 0, 0, "sim/quantizer/som yaml recorded in a saved policy");
    v("execute_temperature", execute_temperature, 0.0, 1e9, "execute: 0 greedy, > 0 Boltzmann sampling");
    v("sync_tolerance", sync_tolerance, 0.0, 10.0, "[s] 0: identical stamps; > 0: nearest within this");
    v("resend_after", resend_after, 0.0, 3600.0, "[s] re-send the last command on a repeated stamp after this");
    v("shutdown_when_done", shutdown_when_done, 0, 1, "learn: shut down when done");
    v("min_rate", min_rate, 0.0, 1e6, "[Hz] lowest healthy state rate");
    v("max_rate", max_rate, 0.0, 1e9, "[Hz] highest healthy state rate");
    v("marker_height", marker_height, -10.0, 10.0, "[m] rviz text height above base_link");
    v("control_period", control_period, 0.0, 60.0, "[s] real time: a fresh state is due every period (0: off)");
    v("on_missing_state", on_missing_state, 0, 0, "real time, no fresh state in a period: stop or hold");
    v("max_hold_periods", max_hold_periods, 0, 1e6, "hold: stop after this many missed periods in a row (0: never)");
    v("latency_window", latency_window, 1, 1e6, "commands in the latency percentile window");
    v("max_state_age", max_state_age, 0.0, 3600.0, "[s] real time: older halves are stale, dropped (0: off)");
    v("clock_jump_threshold", clock_jump_threshold, 0.0, 1e6, "[s] sim time: the clock going back by more = a jump back");
  }
};

// ---------------------------------------------------------------------------------------------------------
// PolicyAgent: the node's logic on plain values.

/** @brief The tracker's output, as the agent needs it. */
struct VisionInput {
  ros::Time stamp;
  bool visible = false;
  double cx_norm = 0.0;  //!< [-] centroid x / image width (visible only)
  double size_measure = 0.0;
  int state = 0;         //!< the tracker's vision state 0..10
};

/** @brief The quantizer's output, as the agent needs it. */
struct SonarInput {
  ros::Time stamp;
  int state = 0;        //!< sonar state 0..state_count-1
  int zone = 0;         //!< SonarState::FAR or NEAR
};

/** @brief An episode end (simulator event or a hardware reward source). */
struct EpisodeInput {
  ros::Time stamp;      //!< stamp of the terminal observation
  uint32_t episode = 0; //!< index of the episode that ended
  sim::Outcome outcome = sim::Outcome::None;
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
  ros::Time stamp;
  ros::Time vision_stamp;  //!< stamp of the observation (camera frame) of the released pair
  int action = -1;         //!< command (kDecide, kHold, kRepeat)
  int state = 0;           //!< combined state
  int vision = 0;          //!< vision state used (lost side from the agent's memory)
  int sonar = 0;
  int sonar_zone = 0;
  int periods = 0;         //!< control periods of the current decision so far
  double temperature = 0;  //!< effective temperature of this decision (0: greedy)
  uint32_t episode = 0;    //!< episode in progress (for kTerminal: the one that ended)
  sim::Outcome outcome = sim::Outcome::None;  //!< kTerminal
};

/** @brief The agent's fixed settings. */
struct AgentConfig {
  bool learn = false;                   //!< Q updates and Boltzmann sampling (else greedy / execute_temperature)
  uint64_t seed = 1;                    //!< base seed of the per-episode random streams
  learning::LearnConfig learning;       //!< alpha, gamma, repetition, Boltzmann schedule
  double execute_temperature = 0.0;     //!< execute mode
  long long max_episodes = 0;           //!< learn mode: done after this many episodes (0: never)
  int window = 100;                     //!< episodes in the moving success window
  double target_success = 1.0;          //!< learn mode: done when a full window's success rate exceeds this (>= 1: never)
  double sync_tolerance = 0.0;          //!< [s] see the file comment
  vision::VisionStateConfig vision;     //!< the lost-side memory's default side
};

/** @brief Counters for monitoring. */
struct AgentCounters {
  uint64_t states = 0, decisions = 0, updates = 0, repeats = 0;
  uint64_t events = 0;               //!< episode events received
  uint64_t episodes = 0, successes = 0, collisions = 0, timeouts = 0, resets = 0;
  uint64_t late_events = 0;          //!< events that came after their terminal state was answered
  uint64_t stale_messages = 0;       //!< halves older than the released stamp, or never completed
  uint64_t out_of_order = 0;         //!< real-time pairing: a half older than the last one of its topic (dropped)
  uint64_t clock_jumps = 0;          //!< restarts of the pairing after the clock jumped back
  uint64_t lost_side_disagreements = 0;  //!< tracker's lost side differs from the agent's
};

/**
 * @brief Pairs, orders and acts (see the file comment). Deterministic: the same inputs in any order
 * consistent with each topic's own order give the same steps and the same table.
 */
class PolicyAgent {
 public:
  /** @param q the table (states = 11 x sonar_states), owned by the agent from now on. */
  PolicyAgent(const AgentConfig& config, learning::QTable q, int sonar_states);

  /** @brief Feed one message; returns the steps it released (usually 0 or 1). */
  std::vector<AgentStep> addVision(const VisionInput& v);
  std::vector<AgentStep> addSonar(const SonarInput& s);
  std::vector<AgentStep> addEpisode(const EpisodeInput& e);

  /**
   * @brief The clock jumped back (a restarted simulator's /clock): forgets every pending half, event
   * and the decision in progress (no update), resets the lost-side memory; the messages of the new
   * time line then pair as from the start. Counted in clock_jumps.
   */
  void restartPairing();
  /** @brief Stamp of the last released pair (zero before the first). */
  ros::Time lastReleasedStamp() const { return any_released_ ? released_stamp_ : ros::Time(); }

  const learning::QTable& table() const { return q_; }
  const AgentCounters& counters() const { return counters_; }
  const learning::StateSpace& space() const { return space_; }
  /** @brief Success rate over the last `window` finished episodes (resets excluded). */
  double windowSuccess() const;
  int windowSize() const { return static_cast<int>(window_.size()); }
  /** @brief Learn mode: max_episodes reached or the target success rate exceeded. */
  bool done() const { return done_; }
  /** @brief Index of the episode in progress. */
  uint32_t episode() const { return episode_; }
  /** @brief True when the table changed since the last call to clearDirty(). */
  bool dirty() const { return dirty_; }
  void clearDirty() { dirty_ = false; }
  /** @brief Temperature of the current episode's schedule (learn) or execute_temperature. */
  double scheduledTemperature() const { return temperature_; }
  /** @brief Per-episode outcomes so far (sim::Outcome as int). */
  const std::vector<int>& outcomes() const { return outcomes_; }

 private:
  struct Slot {
    std::vector<VisionInput> vision;
    std::vector<SonarInput> sonar;
    size_t released = 0;
  };
  struct Decision {
    bool active = false;
    int state = 0;
    int action = 0;
    int periods = 0;
  };
  /** What processing an ordinary state changed, so that a late event can undo it. */
  struct Undo {
    bool valid = false;
    Decision decision;      //!< before
    bool updated = false;   //!< a Q update happened
    int s = 0, a = 0;
    double old_q = 0.0;
    int state = 0;          //!< the combined state that was processed
    int sent = -1;          //!< the command that was sent
  };

  void pump(std::vector<AgentStep>& out);
  void release(const ros::Time& t, size_t k, const VisionInput& v, const SonarInput& s, std::vector<AgentStep>& out);
  void lateEvent(const EpisodeInput& e, std::vector<AgentStep>& out);
  int visionState(const VisionInput& v);
  AgentStep makeStep(AgentStep::Role role, const ros::Time& t, int state, int vision, const SonarInput& s) const;

  void ordinary(AgentStep& step);
  void terminal(AgentStep& step, const EpisodeInput& e);
  void first(AgentStep& step);
  void decide(AgentStep& step);
  void startEpisode();
  void finishEpisode(const EpisodeInput& e);
  void update(int s, int a, double reward, int s_next, bool terminal, int periods, Undo* undo);

  AgentConfig c_;
  learning::QTable q_;
  learning::StateSpace space_;
  vision::VisionState memory_;
  std::vector<learning::Transition> episode_transitions_;  //!< lambda > 0: this episode's decisions, applied at its end
  std::vector<uint32_t> visits_;  //!< decisions taken per state (updates applied), as learning::learn counts them

  // exact pairing
  std::map<ros::Time, Slot> slots_;
  std::map<ros::Time, EpisodeInput> events_;
  bool any_released_ = false;
  ros::Time released_stamp_;
  size_t released_at_stamp_ = 0;
  VisionInput released_vision_[2];  //!< the first two pairs released at released_stamp_
  SonarInput released_sonar_[2];
  bool released_as_ordinary_ = false;  //!< pair 0 at released_stamp_ was answered as an ordinary state
  // approximate pairing
  std::deque<VisionInput> pending_vision_;
  std::deque<SonarInput> pending_sonar_;
  bool approx_end_pending_ = false;
  ros::Time newest_vision_, newest_sonar_;  //!< approximate pairing: the newest half of each topic so far

  Decision decision_;
  Undo undo_;
  bool recovering_ = false;   //!< late event: the command already sent is the next episode's first decision
  int recover_action_ = -1;
  int last_state_ = -1;
  int last_vision_ = 0;
  SonarInput last_sonar_;

  uint32_t episode_ = 0;
  bool episode_started_ = false;
  std::mt19937_64 rng_;
  double temperature_ = 0.0;
  std::unique_ptr<learning::QController> controller_;
  int last_action_ = -1;

  std::deque<bool> window_;
  int window_successes_ = 0;
  std::vector<int> outcomes_;
  bool done_ = false;
  bool dirty_ = false;
  AgentCounters counters_;
};

// ---------------------------------------------------------------------------------------------------------
// PolicyRos

class PolicyRos {
 public:
  /**
   * @brief Reads and checks the parameters, loads the policy (or the map for a fresh table).
   * @throws ParamError naming a bad parameter, learning::PolicyError on a missing, corrupt or
   *         mismatched policy.
   */
  PolicyRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  ~PolicyRos();

  /** @brief Learn mode: writes the table now (atomically, to save_dir); returns false on failure (logged). */
  bool save();
  /** @brief A fatal runtime condition (a quantizer with another map) made the node stop. */
  bool failed() const { return failed_; }

 private:
  void onObservation(const TargetObservation::ConstPtr& msg);
  void onSonarState(const SonarState::ConstPtr& msg);
  void onEpisode(const EpisodeEvent::ConstPtr& msg);
  void handle(const std::vector<AgentStep>& steps);
  /** @param camera_stamp the camera frame the command answers (zero: none, no latency sample) */
  void publishCommand(int action, const ros::Time& stamp, const ros::Time& camera_stamp = ros::Time());
  void publishLevels(int left, int right, const ros::Time& stamp);
  void checkClock();
  /** Real-time pairing: true (counted, warned) when @p stamp is older than max_state_age. */
  bool tooOld(const ros::Time& stamp, const char* what);
  void onDeadlineTimer(const ros::WallTimerEvent&);
  void publishStatus(const AgentStep& step);
  void finish();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  std::string summaryJson() const;
  std::string curveCsv() const;

  /** What the episode event said about an episode (for learning_curve.csv). */
  struct EpisodeRecord {
    uint32_t steps = 0;
    double distance = 0.0;  //!< [m] start robot centre to target centre
  };
  /** One row of learning_curve.csv (the trainer's columns). */
  struct CurveRow {
    uint32_t episode = 0;
    int outcome = 0;
    int steps = 0;
    double distance = 0.0;
    long long decisions = 0;
    double temperature = 0.0;
    double window_success = 0.0;
    double wall_s = 0.0;
  };

  ros::NodeHandle nh_, nh_priv_;
  PolicyRosConfig cfg_;
  learning::TrainConfig train_;
  learning::TrainSetup setup_;  //!< recorded in a saved policy's config.yaml
  sonar::KohonenMap map_{1, 1, sonar::Topology::kRectangular, 7, 1.0};
  int sonar_states_ = 0;
  std::unique_ptr<PolicyAgent> agent_;

  ros::Subscriber obs_sub_, sonar_sub_, episode_sub_;
  ros::Publisher cmd_pub_, status_pub_, marker_pub_;
  ros::WallTimer save_timer_, diag_timer_, deadline_timer_;
  diagnostic_updater::Updater updater_;
  double freq_min_ = 0.0, freq_max_ = 0.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> state_rate_;

  int last_action_ = -1;
  ros::Time last_cmd_stamp_;
  ros::WallTime last_cmd_wall_;
  ros::WallTime last_input_wall_;
  double latency_sum_ = 0.0, latency_max_ = 0.0, processing_sum_ = 0.0, processing_max_ = 0.0;
  uint64_t window_commands_ = 0, commands_ = 0, resends_ = 0;
  uint64_t diag_late_ = 0;
  // Deadline accounting (real time): control periods without a fresh state and what was done then.
  ros::WallTime last_fresh_wall_;  //!< when the last pair was released (zero: none yet)
  ros::Time clock_high_;           //!< simulated time: the latest clock seen (a jump back restarts the pairing)
  uint64_t missed_periods_ = 0, stopped_periods_ = 0, held_periods_ = 0, missed_in_row_ = 0;
  uint64_t diag_missed_ = 0;
  uint64_t too_old_ = 0;           //!< halves dropped as older than max_state_age
  /** The last `size` samples of a latency [s] and their percentiles. */
  struct LatencyWindow {
    size_t size = 1000;
    std::vector<double> ring;
    size_t next = 0;
    uint64_t total = 0;
    void add(double x);
    /** p in (0, 1]: the smallest sample with at least p of the window at or below it (0 when empty). */
    double percentile(double p) const;
  };
  // Wall clock, real time: camera stamp -> command publication, and -> the observation's arrival here.
  LatencyWindow latency_, obs_latency_;
  std::map<uint32_t, EpisodeRecord> records_;
  std::vector<CurveRow> curve_;
  long long decisions_at_start_ = 0;
  bool finished_ = false;
  bool failed_ = false;
  bool saved_ = false;            //!< the table, summary and curve on disk are the current ones
  size_t saved_curve_rows_ = 0;
  ros::WallTime start_wall_;
};

}  // namespace yamabico_rl
