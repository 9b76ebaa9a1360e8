#pragma once
/**
 * @file policy_ros.h
 * @brief Node `q_policy`: the ROS face of learning::OnlineAgent (learning/online_agent.h), which combines
 * the vision state (target_tracker) and the sonar state (sonar_quantizer) into one of 2464 states and drives
 * the wheels by a policy of any kind (learning/policy.h: the Q table, or a network), greedy (execute) or
 * learning, with exactly the decision loop of learning::runEpisode, so that learning through the lockstep
 * graph gives the policy of learning::learn in one process (test/ros/test_equivalence.cpp). This wrapper
 * keeps the parameters, the topics, the real-time deadline accounting, the latency figures, saving and
 * diagnostics; pairing, ordering, deciding and learning are the agent's.
 *
 * Topics (relative, remap as needed):
 *  - in  `target/observation` (yamabico_rl/TargetObservation) and `sonar/state` (yamabico_rl/SonarState),
 *    paired by header stamp (OnlineAgent)
 *  - in  `episode` (yamabico_rl/EpisodeEvent): the end of an episode, its outcome (the reward) and the stamp
 *    of its terminal observation. The simulator publishes it; on hardware any node that decides success (a
 *    bumper, an operator's button, a detector) can publish the same message here with the stamp of the
 *    sensor data at which the outcome happened.
 *  - out `wheel_cmd` (yamabico_rl/WheelCommand), header stamp = the state's stamp (latency = now - stamp)
 *  - out `q_policy/status` (yamabico_rl/PolicyStatus) and `q_policy/marker` (visualization_msgs/Marker, a
 *    text above base_link), one per state
 *  - out `/diagnostics`: state rate, latency (camera stamp -> wheel command, p50 / p99 over the last
 *    latency_window commands, wall clock, real time only), episodes, success rate, ordering anomalies,
 *    deadline accounting
 *
 * Real time (sync_tolerance > 0) deadline accounting: a fresh (paired) state is due every control period of
 * wall time (the control_period of the sim.yaml the policy was trained under, or the parameter control_period); on each period with none for 1.5 control periods the node counts a missed period and either
 * stops the wheels (on_missing_state stop, the default: a 0/0 command stamped now) or re-sends the last
 * command (hold, at most max_hold_periods in a row, then stop). Lockstep (sync_tolerance = 0) has no
 * deadline: the simulator waits for the command.
 *
 * Faults: with real-time pairing a half older than max_state_age by the node's clock is stale, dropped
 * (counted); the agent drops halves out of order. On simulated time, /clock going back by more than
 * clock_jump_threshold (a restarted simulator; the node looks at each message and every second) restarts
 * the pairing (OnlineAgent::restartPairing; counted, warned).
 *
 * Private parameters: config/policy.yaml (the node's own, PolicyRosConfig) and the trainer's
 * (config/train.yaml, learning::TrainConfig: seed, max_episodes, window, target_success, learning/...; the
 * others are accepted and unused). With a policy that records its training configuration, its values are
 * the defaults.
 */
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/common/latency_window.h"
#include "yamabico_rl/learning/online_agent.h"
#include "yamabico_rl/learning/trainer.h"
#include "yamabico_rl/ros/diagnostics.h"

namespace yamabico_rl {

namespace names {
constexpr const char* kPolicyStatus = "q_policy/status";  //!< yamabico_rl/PolicyStatus
constexpr const char* kPolicyMarker = "q_policy/marker";  //!< visualization_msgs/Marker (text)
}  // namespace names

/** @brief The node's own parameters (config/policy.yaml documents each). */
struct PolicyRosConfig {
  std::string mode = "execute";    //!< execute (greedy) or learn (exploration + learning)
  std::string policy;              //!< policy directory to load; empty: an all-zero table (learn mode)
  std::string map_file;            //!< the quantizer's Kohonen map: required without a policy, else must equal the policy's
  std::string save_dir;            //!< learn mode: the policy directory the policy is saved to (required)
  double save_period = 60.0;       //!< [s] wall time between periodic saves; 0: only when done and at shutdown
  std::string tracker_config;      //!< tracker.yaml of the running tracker (its default_lost_side); empty: the policy's record
  std::string config_dir;          //!< sim.yaml, quantizer.yaml, som.yaml recorded in a saved policy (learn from zero)
  std::string profile;             //!< profiles laid over config_dir's files and sim_config (common/config_profile.h)
  std::string sim_config;          //!< learn mode: the simulator the node learns in, recorded in the saved policy; empty: the record's
  double execute_temperature = 0;  //!< execute mode: 0 greedy (ties broken at random), > 0 Boltzmann sampling
  double sync_tolerance = 0.0;     //!< [s] 0: pair by identical stamps; > 0: nearest within this (real time)
  double resend_after = 0.5;       //!< [s] wall time after which a repeated stamp re-sends the last command
  bool shutdown_when_done = true;  //!< learn mode: save and shut down at max_episodes or the target success rate
  double min_rate = 1.0;           //!< [Hz] state rate below this is a diagnostics warning
  double max_rate = 10000.0;       //!< [Hz] state rate above this is a diagnostics warning
  double marker_height = 0.8;      //!< [m] height of the rviz text above base_link
  double control_period = 0.0;     //!< [s] wall; real time (sync_tolerance > 0): a fresh state is due every period (0: the policy's sim.yaml control_period)
  std::string on_missing_state = "stop";  //!< real time: a period without a fresh state: stop (wheels 0/0) or hold (re-send the last command)
  int max_hold_periods = 5;        //!< hold: stop anyway after this many missed periods in a row (0: hold forever)
  int latency_window = 1000;       //!< commands over which the latency percentiles are taken
  double max_state_age = 1.0;      //!< [s] real-time pairing: a half older than this by the node's clock is stale, dropped (0: any age)
  double clock_jump_threshold = 0.0;  //!< [s] simulated time: /clock going back by more than this is a jump back (restart)

  template <class V>
  void visit(V& v) {
    v("mode", mode, 0, 0, "execute (greedy) or learn (exploration + learning)");
    v("policy", policy, 0, 0, "policy directory to load; empty: start from zero (learn)");
    v("map_file", map_file, 0, 0, "the quantizer's Kohonen map (required without a policy)");
    v("save_dir", save_dir, 0, 0, "learn mode: policy directory to save to");
    v("save_period", save_period, 0.0, 1e7, "[s] between periodic saves (0: when done and at shutdown)");
    v("tracker_config", tracker_config, 0, 0, "tracker.yaml of the running tracker (default_lost_side)");
    v("config_dir", config_dir, 0, 0, "sim/quantizer/som yaml recorded in a saved policy");
    v("profile", profile, 0, 0, "profiles laid over config_dir's files and sim_config");
    v("sim_config", sim_config, 0, 0, "learn: the simulator learned in, recorded in the saved policy");
    v("execute_temperature", execute_temperature, 0.0, 1e9, "execute: 0 greedy, > 0 Boltzmann sampling");
    v("sync_tolerance", sync_tolerance, 0.0, 10.0, "[s] 0: identical stamps; > 0: nearest within this");
    v("resend_after", resend_after, 0.0, 3600.0, "[s] re-send the last command on a repeated stamp after this");
    v("shutdown_when_done", shutdown_when_done, 0, 1, "learn: shut down when done");
    v("min_rate", min_rate, 0.0, 1e6, "[Hz] lowest healthy state rate");
    v("max_rate", max_rate, 0.0, 1e9, "[Hz] highest healthy state rate");
    v("marker_height", marker_height, -10.0, 10.0, "[m] rviz text height above base_link");
    v("control_period", control_period, 0.0, 60.0, "[s] real time: a fresh state is due every period (0: the policy's own)");
    v("on_missing_state", on_missing_state, 0, 0, "real time, no fresh state in a period: stop or hold");
    v("max_hold_periods", max_hold_periods, 0, 1e6, "hold: stop after this many missed periods in a row (0: never)");
    v("latency_window", latency_window, 1, 1e6, "commands in the latency percentile window");
    v("max_state_age", max_state_age, 0.0, 3600.0, "[s] real time: older halves are stale, dropped (0: off)");
    v("clock_jump_threshold", clock_jump_threshold, 0.0, 1e6, "[s] sim time: the clock going back by more = a jump back");
  }
};

class PolicyRos {
 public:
  /**
   * @brief Reads and checks the parameters, loads the policy (or the map for a fresh table).
   * @throws ParamError naming a bad parameter, learning::PolicyError on a missing, corrupt or
   *         mismatched policy.
   */
  PolicyRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  ~PolicyRos();

  /** @brief Learn mode: writes the policy now (atomically, to save_dir); returns false on failure (logged). */
  bool save();
  /** @brief 1 when a fatal runtime condition (a quantizer with another map) made the node stop, else 0. */
  int exitStatus() const { return failed_ ? 1 : 0; }

 private:
  void onObservation(const TargetObservation::ConstPtr& msg);
  void onSonarState(const SonarState::ConstPtr& msg);
  void onEpisode(const EpisodeEvent::ConstPtr& msg);
  void handle(const std::vector<learning::AgentStep>& steps);
  /** @param camera_stamp the camera frame the command answers (zero: none, no latency sample) */
  void publishCommand(int action, const ros::Time& stamp, const ros::Time& camera_stamp = ros::Time());
  void publishLevels(int left, int right, const ros::Time& stamp);
  void checkClock();
  /** Real-time pairing: true (counted, warned) when @p stamp is older than max_state_age. */
  bool tooOld(const ros::Time& stamp, const char* what);
  void onDeadlineTimer(const ros::WallTimerEvent&);
  void publishStatus(const learning::AgentStep& step);  // q_policy/status and q_policy/marker
  void finish();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  std::string summaryJson() const;

  ros::NodeHandle nh_, nh_priv_;
  PolicyRosConfig cfg_;
  learning::TrainSetup setup_;  //!< recorded in a saved policy's config.yaml; setup_.train: the node's values
  int sonar_states_ = 0;
  std::unique_ptr<learning::OnlineAgent> agent_;

  ros::Subscriber obs_sub_, sonar_sub_, episode_sub_;
  ros::Publisher cmd_pub_, status_pub_, marker_pub_;
  ros::WallTimer save_timer_, deadline_timer_;
  NodeDiagnostics diagnostics_;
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
  // Wall clock, real time: camera stamp -> command publication, and -> the observation's arrival here.
  LatencyWindow latency_, obs_latency_;
  bool finished_ = false;
  bool failed_ = false;
  bool saved_ = false;            //!< the policy, summary and curve on disk are the current ones
  size_t saved_curve_rows_ = 0;
  ros::WallTime start_wall_;
};

}  // namespace yamabico_rl
