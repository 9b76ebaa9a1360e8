#include "yamabico_rl/ros/policy_ros.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <visualization_msgs/Marker.h>

#include "yamabico_rl/PolicyStatus.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/ros/wrapper_nodelet.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {

using learning::AgentStep;

namespace {

/** The node's own parameters and the trainer's, read and checked together. */
struct NodeParams {
  PolicyRosConfig& node;
  learning::TrainConfig& train;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    train.visit(v);
  }
};

}  // namespace

PolicyRos::PolicyRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), diagnostics_(nh, nh_priv, "q_policy", [this] { checkClock(); }) {
  start_wall_ = ros::WallTime::now();
  // The policy first: the configuration it was trained under gives the defaults of the parameters.
  std::string policy_dir;
  nh_priv_.getParam("policy", policy_dir);
  std::unique_ptr<learning::Policy> policy;
  bool have_record = false;
  if (!policy_dir.empty()) {
    learning::PolicyWithSetup p = learning::loadPolicyWithSetup(policy_dir, "", {vision::kNumVisionStates, 0});
    policy = std::move(p.loaded.policy);
    setup_ = p.setup;
    have_record = p.recorded;
  }
  learning::TrainConfig& train = setup_.train;
  NodeParams all{cfg_, train};
  ros_params::load(nh_priv_, all);
  auto pname = [&](const std::string& n) { return "parameter '" + nh_priv_.resolveName(n) + "'"; };

  try {
    train.learn.check();
  } catch (const ParamError& e) {
    throw ParamError(std::string(e.what()) + " (under " + nh_priv_.getNamespace() + "/learning/)");
  }
  const bool learn = cfg_.mode == "learn";
  if (!learn && cfg_.mode != "execute") throw ParamError(pname("mode") + " = '" + cfg_.mode + "' must be 'execute' or 'learn'");
  if (!learn && !policy) {
    throw ParamError(pname("policy") + " is empty: execute mode needs a policy directory (train one with "
                     "`./yamabico train --out DIR`, or use mode learn)");
  }
  if (learn) {
    if (cfg_.save_dir.empty()) throw ParamError(pname("save_dir") + " is empty: learn mode saves its policy there");
    if (train.batchSize() != 1) {
      throw ParamError(pname("batch") + " = " + std::to_string(train.batch) + " with " + pname("workers") + " = " +
                       std::to_string(train.workers) +
                       ": the graph updates after every episode, so the batch must be 1 (as in the trainer's online mode)");
    }
    if (train.lem) {
      throw ParamError(pname("lem/enabled") + " is true: the simulator node draws full-task scenarios only; set it "
                       "false (easy missions are the in-process trainer's)");
    }
    try {
      makeDirectories(cfg_.save_dir);
    } catch (const std::exception& e) {
      throw ParamError(pname("save_dir") + ": " + e.what());
    }
  }
  if (cfg_.sync_tolerance == 0.0 && cfg_.resend_after <= 0.0) {
    throw ParamError(pname("resend_after") + " must be > 0 with exact stamps (a repeated stamp would double the command)");
  }
  if (!(cfg_.max_rate > cfg_.min_rate)) throw ParamError(pname("max_rate") + " must be greater than min_rate");
  if (cfg_.on_missing_state != "stop" && cfg_.on_missing_state != "hold") {
    throw ParamError(pname("on_missing_state") + " = '" + cfg_.on_missing_state + "' must be 'stop' or 'hold'");
  }

  // The map: the policy's, which the quantizer must run too; or the given file for a fresh table.
  if (policy) {
    if (!cfg_.map_file.empty() &&
        sonar::somMapToString(sonar::loadSomMap(cfg_.map_file)) != sonar::somMapToString(policy->map())) {
      throw learning::PolicyError(pname("map_file") + ": '" + cfg_.map_file + "' is not the map the policy '" +
                                  policy_dir + "' was learned with; run the quantizer with the policy's map");
    }
  } else {
    if (cfg_.map_file.empty()) {
      throw ParamError(pname("map_file") + " is empty: a table learned from zero is saved with the quantizer's "
                       "Kohonen map; pass the map file the sonar_quantizer runs");
    }
    const sonar::KohonenMap map = sonar::loadSomMap(cfg_.map_file);
    policy = std::make_unique<learning::TablePolicy>(
        learning::QTable(vision::kNumVisionStates * (map.nodeCount() + sonar::kNearCodes), learning::kNumActions,
                         train.learn.initial_q),
        map, train.learn);
  }
  const sonar::KohonenMap& map = policy->map();
  sonar_states_ = map.nodeCount() + sonar::kNearCodes;

  // What a saved policy records: the policy's record, or the package's files, with this node's values.
  if (!have_record && !cfg_.config_dir.empty()) {
    try {
      const learning::TrainConfig node_train = train;
      setup_ = learning::loadTrainSetup(ConfigSet(cfg_.config_dir, cfg_.profile));
      setup_.train = node_train;
    } catch (const std::exception& e) {
      throw ParamError(pname("config_dir") + ": " + e.what());
    }
  }
  // Learning continued from a policy goes on in the world the launch runs, which the saved policy records.
  if (learn && !cfg_.sim_config.empty()) {
    try {
      sim::SimConfig world;
      ConfigSet(cfg_.config_dir.empty() ? cfg_.sim_config.substr(0, cfg_.sim_config.rfind('/')) : cfg_.config_dir,
                cfg_.profile)
          .load("sim.yaml", world, false, cfg_.sim_config);
      world.check();
      setup_.sim = world;
    } catch (const std::exception& e) {
      throw ParamError(pname("sim_config") + ": " + e.what());
    }
  }
  if (!cfg_.tracker_config.empty()) {
    try {
      vision::TrackerConfig tc;
      loadYamlParams(cfg_.tracker_config, tc);
      tc.check();
      setup_.tracker = tc;
    } catch (const std::exception& e) {
      throw ParamError(pname("tracker_config") + ": " + e.what());
    }
  } else if (!have_record) {
    ROS_WARN("q_policy: no tracker_config and no recorded configuration: the lost-side memory starts on the "
             "default side '%s'", setup_.tracker.state.default_lost_side.c_str());
  }

  learning::OnlineAgentConfig ac;
  ac.learn = learn;
  ac.seed = static_cast<uint64_t>(setup_.train.seed);
  ac.learning = setup_.train.learn;
  ac.execute_temperature = cfg_.execute_temperature;
  ac.max_episodes = setup_.train.max_episodes;
  ac.window = setup_.train.window;
  ac.target_success = setup_.train.target_success;
  ac.sync_tolerance = cfg_.sync_tolerance;
  ac.vision = setup_.tracker.state;
  const std::string kind = policy->kind();
  agent_ = std::make_unique<learning::OnlineAgent>(ac, std::move(policy), sonar_states_);

  cmd_pub_ = nh_.advertise<WheelCommand>(names::kWheelCmd, 10);
  status_pub_ = nh_.advertise<PolicyStatus>(names::kPolicyStatus, 10);
  marker_pub_ = nh_.advertise<visualization_msgs::Marker>(names::kPolicyMarker, 10);
  freq_min_ = cfg_.min_rate;
  freq_max_ = cfg_.max_rate;
  state_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&freq_min_, &freq_max_, 0.1, 10), "state rate");
  diagnostics_.updater().add(*state_rate_);
  diagnostics_.updater().add("q_policy", this, &PolicyRos::diagnose);
  latency_.size = obs_latency_.size = static_cast<size_t>(cfg_.latency_window);
  // The decision period is the one the policy was trained with (its sim.yaml), unless given.
  if (cfg_.control_period <= 0.0) cfg_.control_period = setup_.sim.control_period;
  if (cfg_.sync_tolerance > 0.0) {
    deadline_timer_ = nh_.createWallTimer(ros::WallDuration(cfg_.control_period), &PolicyRos::onDeadlineTimer, this);
    ROS_INFO("q_policy: a fresh state is due every %.3f s; without one: %s", cfg_.control_period,
             cfg_.on_missing_state.c_str());
  }
  if (learn && cfg_.save_period > 0.0) {
    save_timer_ = nh_.createWallTimer(ros::WallDuration(cfg_.save_period), [this](const ros::WallTimerEvent&) {
      if (agent_->dirty()) save();
    });
  }
  ROS_INFO("q_policy: %s mode, %s policy %s, %d x %d states (map %dx%d, %d nodes), seed %d%s", cfg_.mode.c_str(),
           kind.c_str(), policy_dir.empty() ? "from zero" : ("'" + policy_dir + "'").c_str(), vision::kNumVisionStates,
           sonar_states_, agent_->policy().map().cols(), agent_->policy().map().rows(),
           agent_->policy().map().nodeCount(), setup_.train.seed,
           learn ? (", saving to '" + cfg_.save_dir + "'").c_str() : "");
  // Last: in a nodelet manager the callbacks may start at once, on another thread.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  episode_sub_ = nh_.subscribe(names::kEpisode, 100, &PolicyRos::onEpisode, this, hints);
  obs_sub_ = nh_.subscribe(names::kTargetObservation, 100, &PolicyRos::onObservation, this, hints);
  sonar_sub_ = nh_.subscribe(names::kSonarState, 100, &PolicyRos::onSonarState, this, hints);
}

PolicyRos::~PolicyRos() {
  save();  // learn mode: the policy as it is at shutdown (or when the nodelet is unloaded)
  if (missed_periods_ > 0) {
    ROS_INFO("q_policy: %llu control periods without a fresh state (%llu stopped, %llu held)",
             static_cast<unsigned long long>(missed_periods_), static_cast<unsigned long long>(stopped_periods_),
             static_cast<unsigned long long>(held_periods_));
  }
}

void PolicyRos::checkClock() {
  if (!agent_ || !ros::Time::isSimTime() || finished_ || failed_) return;
  const ros::Time now = ros::Time::now();
  if (now.isZero()) return;  // no clock yet
  const ros::Time high = clock_high_;
  clock_high_ = now;
  if (high.isZero() || now + ros::Duration(cfg_.clock_jump_threshold) >= high) {
    if (now < high) clock_high_ = high;
    return;
  }
  agent_->restartPairing();
  ROS_WARN("q_policy: the clock jumped back from %.3f to %.3f s (a restarted simulator?): pairing restarted, the "
           "episode in progress abandoned (clock jumps: %llu)", high.toSec(), now.toSec(),
           static_cast<unsigned long long>(agent_->counters().clock_jumps));
  last_cmd_stamp_ = ros::Time();
  last_fresh_wall_ = ros::WallTime();
  missed_in_row_ = 0;
}

bool PolicyRos::tooOld(const ros::Time& stamp, const char* what) {
  if (cfg_.sync_tolerance <= 0.0 || cfg_.max_state_age <= 0.0) return false;
  const ros::Time now = ros::Time::now();
  if (now.isZero()) return false;
  const double age = (now - stamp).toSec();
  if (age <= cfg_.max_state_age) return false;
  ++too_old_;
  ROS_WARN_THROTTLE(1.0, "q_policy: dropped a %s %.3f s old (max_state_age %.3f s; stale messages: %llu): a late "
                    "sensor, or clocks of two machines apart?", what, age, cfg_.max_state_age,
                    static_cast<unsigned long long>(too_old_));
  return true;
}

void PolicyRos::onDeadlineTimer(const ros::WallTimerEvent&) {
  if (finished_ || failed_ || last_fresh_wall_.isZero()) return;  // no deadline before the first state
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last_fresh_wall_).toSec() < 1.5 * cfg_.control_period) return;
  ++missed_periods_;
  ++missed_in_row_;
  const bool hold = cfg_.on_missing_state == "hold" && last_action_ >= 0 &&
                    (cfg_.max_hold_periods == 0 || missed_in_row_ <= static_cast<uint64_t>(cfg_.max_hold_periods));
  if (hold) {
    ++held_periods_;
    const sim::WheelLevels l = learning::actionLevels(last_action_);
    publishLevels(l.left, l.right, last_cmd_stamp_);
  } else {
    ++stopped_periods_;
    publishLevels(0, 0, ros::Time::now());
  }
  ROS_WARN_THROTTLE(1.0, "q_policy: no fresh state for %.0f ms: %s (missed periods %llu: %llu stopped, %llu held)",
                    1e3 * (now - last_fresh_wall_).toSec(), hold ? "holding the last command" : "stopping",
                    static_cast<unsigned long long>(missed_periods_), static_cast<unsigned long long>(stopped_periods_),
                    static_cast<unsigned long long>(held_periods_));
}

void PolicyRos::onObservation(const TargetObservation::ConstPtr& msg) {
  if (finished_ || failed_) return;
  checkClock();
  last_input_wall_ = ros::WallTime::now();
  if (!ros::Time::isSimTime() && !msg->header.stamp.isZero()) obs_latency_.add((ros::Time::now() - msg->header.stamp).toSec());
  if (!vision::validState(msg->state)) {
    ROS_WARN_THROTTLE(1.0, "q_policy: dropped a target observation with vision state %d (0..10 expected)", msg->state);
    return;
  }
  if (tooOld(msg->header.stamp, "target observation")) return;
  handle(agent_->addVision(toVisionInput(*msg)));
}

void PolicyRos::onSonarState(const SonarState::ConstPtr& msg) {
  if (finished_ || failed_) return;
  checkClock();
  last_input_wall_ = ros::WallTime::now();
  if (msg->state_count != sonar_states_) {
    ROS_FATAL("q_policy: the sonar_quantizer's map gives %u sonar states, this policy has %d (a %d-node map): run the "
              "quantizer with the policy's map (%s); stopping", msg->state_count, sonar_states_,
              agent_->policy().map().nodeCount(),
              cfg_.policy.empty() ? cfg_.map_file.c_str() : (cfg_.policy + "/som_*.map").c_str());
    failed_ = true;
    ros::shutdown();
    return;
  }
  if (msg->state >= msg->state_count) {
    ROS_WARN_THROTTLE(1.0, "q_policy: dropped a sonar state %u >= state_count %u", msg->state, msg->state_count);
    return;
  }
  if (tooOld(msg->header.stamp, "sonar state")) return;
  handle(agent_->addSonar(toSonarInput(*msg)));
}

void PolicyRos::onEpisode(const EpisodeEvent::ConstPtr& msg) {
  if (finished_ || failed_) return;
  checkClock();
  if (msg->outcome > static_cast<uint8_t>(sim::Outcome::Reset)) {
    ROS_WARN_THROTTLE(1.0, "q_policy: dropped an episode event with outcome %u", msg->outcome);
    return;
  }
  const uint64_t late = agent_->counters().late_events;
  handle(agent_->addEpisode(toEpisodeInput(*msg)));
  if (agent_->counters().late_events != late) {
    ROS_WARN("q_policy: the end of episode %u (stamp %.3f) came after its terminal state was answered; recovered, "
             "but this run is no longer step-for-step the in-process trainer's", msg->episode, msg->header.stamp.toSec());
  }
}

void PolicyRos::handle(const std::vector<AgentStep>& steps) {
  for (const AgentStep& st : steps) {
    switch (st.role) {
      case AgentStep::Role::kDecide:
      case AgentStep::Role::kHold:
        publishCommand(st.action, toRosTime(st.stamp), toRosTime(st.vision_stamp));
        break;
      case AgentStep::Role::kRepeat:
        if (st.action >= 0 && toRosTime(st.stamp) == last_cmd_stamp_ &&
            (ros::WallTime::now() - last_cmd_wall_).toSec() >= cfg_.resend_after) {
          ++resends_;
          publishCommand(st.action, toRosTime(st.stamp));
        }
        break;
      default:
        break;
    }
    if (st.role != AgentStep::Role::kRepeat) {  // a fresh state (also while done or recovering)
      last_fresh_wall_ = ros::WallTime::now();
      missed_in_row_ = 0;
    }
    if (st.role != AgentStep::Role::kRepeat && st.role != AgentStep::Role::kIdle) {
      state_rate_->tick();
      publishStatus(st);
    }
  }
  if (agent_->done() && !finished_) finish();
}

void PolicyRos::publishLevels(int left, int right, const ros::Time& stamp) {
  WheelCommand cmd;
  cmd.header.stamp = stamp;
  cmd.header.frame_id = names::kBaseFrame;
  cmd.left = static_cast<int8_t>(left);
  cmd.right = static_cast<int8_t>(right);
  cmd_pub_.publish(cmd);
}

void PolicyRos::publishCommand(int action, const ros::Time& stamp, const ros::Time& camera_stamp) {
  const sim::WheelLevels levels = learning::actionLevels(action);
  publishLevels(levels.left, levels.right, stamp);
  if (!camera_stamp.isZero() && !ros::Time::isSimTime()) {  // wall clock: the camera frame's age at publication
    latency_.add((ros::Time::now() - camera_stamp).toSec());
  }
  last_action_ = action;
  last_cmd_stamp_ = stamp;
  last_cmd_wall_ = ros::WallTime::now();
  const double latency = (ros::Time::now() - stamp).toSec();
  const double processing = last_input_wall_.isZero() ? 0.0 : (last_cmd_wall_ - last_input_wall_).toSec();
  latency_sum_ += latency;
  latency_max_ = std::max(latency_max_, latency);
  processing_sum_ += processing;
  processing_max_ = std::max(processing_max_, processing);
  ++window_commands_;
  ++commands_;
}

void PolicyRos::publishStatus(const AgentStep& st) {
  if (status_pub_.getNumSubscribers() > 0) status_pub_.publish(toStatusMsg(st, *agent_, cfg_.mode));
  if (marker_pub_.getNumSubscribers() > 0) marker_pub_.publish(policyMarker(st, *agent_, cfg_.mode, cfg_.marker_height));
}

void PolicyRos::finish() {
  finished_ = true;
  ROS_INFO("q_policy: done after %lld episodes (success %.1f %% over the last %d); saving to '%s'",
           agent_->log().episodes(), 100.0 * agent_->windowSuccess(), agent_->windowSize(), cfg_.save_dir.c_str());
  save();
  if (cfg_.shutdown_when_done) ros::shutdown();
}

std::string PolicyRos::summaryJson() const {
  const learning::AgentCounters& c = agent_->counters();
  nlohmann::json j = agent_->log().summary();
  j.update({{"source", "q_policy"},
            {"kind", agent_->policy().kind()},
            {"mode", cfg_.mode},
            {"start_policy", cfg_.policy},
            {"decisions", c.decisions},
            {"updates", c.updates},
            {"late_episode_events", c.late_events},
            {"stale_messages", c.stale_messages},
            {"seed", setup_.train.seed},
            {"wall_s", (ros::WallTime::now() - start_wall_).toSec()}});
  return j.dump(2) + "\n";
}

bool PolicyRos::save() {
  if (cfg_.mode != "learn" || !agent_) return false;
  const learning::EpisodeLog& log = agent_->log();
  if (saved_ && !agent_->dirty() && log.curve().size() == saved_curve_rows_) return true;
  try {
    makeDirectories(cfg_.save_dir);
    writeFileAtomically(cfg_.save_dir + "/learning_curve.csv", log.curveCsv());
    agent_->policy().save(cfg_.save_dir, learning::trainSetupToYaml(setup_), summaryJson());
    agent_->clearDirty();
    saved_ = true;
    saved_curve_rows_ = log.curve().size();
    ROS_INFO("q_policy: saved the policy (%llu updates, %lld episodes) to '%s'",
             static_cast<unsigned long long>(agent_->counters().updates), log.episodes(), cfg_.save_dir.c_str());
    return true;
  } catch (const std::exception& e) {
    ROS_ERROR("q_policy: could not save the policy to '%s': %s", cfg_.save_dir.c_str(), e.what());
    return false;
  }
}

void PolicyRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const learning::AgentCounters& c = agent_->counters();
  const learning::EpisodeLog& log = agent_->log();
  if (failed_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "stopped: the quantizer's map does not fit the policy");
  } else if (c.late_events > diag_late_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "episode events arrived after their terminal state");
  } else if (missed_periods_ > diag_missed_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "control periods without a fresh state (" + cfg_.on_missing_state + ")");
  } else if (finished_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "done");
  } else if (window_commands_ == 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "waiting for states");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, cfg_.mode == "learn" ? "learning" : "executing");
  }
  diag_late_ = c.late_events;
  diag_missed_ = missed_periods_;
  const double n = std::max<double>(1.0, static_cast<double>(window_commands_));
  stat.add("mode", cfg_.mode);
  stat.add("policy kind", agent_->policy().kind());
  stat.add("episode in progress", agent_->episode());
  stat.add("episode events received", c.events);
  stat.add("episodes", log.episodes());
  stat.add("success rate [%] (last episodes)", 100.0 * log.windowSuccess());
  stat.add("episodes in the success window", log.windowSize());
  stat.add("successes / collisions / timeouts / resets",
           std::to_string(log.successes()) + " / " + std::to_string(log.collisions()) + " / " +
               std::to_string(log.timeouts()) + " / " + std::to_string(log.resets()));
  stat.add("exploration (last decision)", agent_->scheduledTemperature());
  stat.add("states", c.states);
  stat.add("decisions", c.decisions);
  stat.add("updates", c.updates);
  stat.add("commands since last report", window_commands_);
  stat.add("latency image stamp -> command, mean [ms] (ROS time; 0 in lockstep)", 1e3 * latency_sum_ / n);
  stat.add("latency image stamp -> command, max [ms]", 1e3 * latency_max_);
  stat.add("processing last input -> command, mean [ms] (wall)", 1e3 * processing_sum_ / n);
  stat.add("processing last input -> command, max [ms]", 1e3 * processing_max_);
  stat.add("re-sent commands (idle republication)", resends_);
  stat.add("late episode events", c.late_events);
  stat.add("stale or unpaired messages", c.stale_messages);
  stat.add("lost-side disagreements with the tracker", c.lost_side_disagreements);
  stat.add("out-of-order messages (dropped)", c.out_of_order);
  stat.add("stale messages older than max_state_age (dropped)", too_old_);
  stat.add("clock jumps back (pairing restarted)", c.clock_jumps);
  // Camera frame stamp -> publication of the wheel command it caused, wall clock (real time only).
  stat.add("latency camera stamp -> command p50 [ms]", 1e3 * latency_.percentile(0.50));
  stat.add("latency camera stamp -> command p99 [ms]", 1e3 * latency_.percentile(0.99));
  stat.add("latency camera stamp -> command max [ms] (window)", 1e3 * latency_.percentile(1.0));
  stat.add("latency window [commands]", latency_.ring.size());
  stat.add("latency samples total", latency_.total);
  stat.add("latency camera stamp -> observation here p50 [ms]", 1e3 * obs_latency_.percentile(0.50));
  stat.add("latency camera stamp -> observation here p99 [ms]", 1e3 * obs_latency_.percentile(0.99));
  stat.add("deadline: control period [s]", cfg_.sync_tolerance > 0.0 ? cfg_.control_period : 0.0);
  stat.add("deadline: on missing state", cfg_.on_missing_state);
  stat.add("deadline: periods without a fresh state", missed_periods_);
  stat.add("deadline: periods stopped", stopped_periods_);
  stat.add("deadline: periods held", held_periods_);
  window_commands_ = 0;
  latency_sum_ = latency_max_ = processing_sum_ = processing_max_ = 0.0;
}

// The same wrapper inside a nodelet manager (with the simulator, tracker and quantizer:
// launch/sim_nodelets.launch). Its callbacks run one at a time (the nodelet's own queue). In learn mode the
// policy is saved when the nodelet is unloaded (~PolicyRos); shutdown_when_done and a quantizer with
// another map end the whole manager, as they end the node.
using QPolicyNodelet = WrapperNodelet<PolicyRos>;

}  // namespace yamabico_rl

PLUGINLIB_EXPORT_CLASS(yamabico_rl::QPolicyNodelet, nodelet::Nodelet)
