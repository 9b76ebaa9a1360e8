#include "yamabico_rl/ros/policy_ros.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <visualization_msgs/Marker.h>

#include "yamabico_rl/PolicyStatus.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/wrapper_nodelet.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {

// =========================================================================================================
// PolicyAgent

PolicyAgent::PolicyAgent(const AgentConfig& config, learning::QTable q, int sonar_states)
    : c_(config), q_(std::move(q)), space_(vision::kNumVisionStates, sonar_states), memory_(config.vision),
      visits_(static_cast<size_t>(q_.states()), 0) {
  c_.learning.check();
  if (c_.learn && (c_.learning.replay_episodes > 0 || c_.learning.alpha_min > 0.0)) {
    // The node learns at a constant rate, online (one-step) or at each episode's end (lambda > 0);
    // these options are the in-process trainer's (learning::QLearner), and learning here with them
    // would silently differ.
    throw std::invalid_argument(
        "q_policy's learn mode implements the updates at a constant alpha without replay; "
        "learning/replay_episodes and learning/alpha_min must be 0 (they are options of ./yamabico train)");
  }
  if (q_.states() != space_.size() || q_.actions() != learning::kNumActions) {
    throw std::invalid_argument("the Q table (" + std::to_string(q_.states()) + " x " + std::to_string(q_.actions()) +
                                ") does not fit the state space (" + std::to_string(space_.size()) + " x 9)");
  }
  q_.setAllowed(c_.learning.actionMask());
  temperature_ = c_.learn ? learning::scheduledTemperature(c_.learning.boltzmann, 0) : c_.execute_temperature;
}

double PolicyAgent::windowSuccess() const {
  return window_.empty() ? 0.0 : static_cast<double>(window_successes_) / static_cast<double>(window_.size());
}

int PolicyAgent::visionState(const VisionInput& v) {
  const int mine = memory_.update(v.visible, v.cx_norm, v.size_measure);
  if (v.visible) return vision::isSeenState(v.state) ? v.state : mine;
  if (vision::validState(v.state) && v.state != mine) ++counters_.lost_side_disagreements;
  return mine;
}

AgentStep PolicyAgent::makeStep(AgentStep::Role role, const ros::Time& t, int state, int vision, const SonarInput& s) const {
  AgentStep st;
  st.role = role;
  st.stamp = t;
  st.state = state;
  st.vision = vision;
  st.sonar = s.state;
  st.sonar_zone = s.zone;
  st.episode = episode_;
  st.temperature = temperature_;
  return st;
}

// --- input ------------------------------------------------------------------------------------------------

std::vector<AgentStep> PolicyAgent::addVision(const VisionInput& v) {
  std::vector<AgentStep> out;
  if (c_.sync_tolerance > 0.0) {
    if (!newest_vision_.isZero() && v.stamp < newest_vision_) {  // out of order: an older frame than one already seen
      ++counters_.out_of_order;
      return out;
    }
    newest_vision_ = v.stamp;
    pending_vision_.assign(1, v);
  } else {
    if (any_released_ && v.stamp < released_stamp_) {
      ++counters_.stale_messages;
      return out;
    }
    slots_[v.stamp].vision.push_back(v);
  }
  pump(out);
  return out;
}

std::vector<AgentStep> PolicyAgent::addSonar(const SonarInput& s) {
  std::vector<AgentStep> out;
  if (s.state < 0 || s.state >= space_.sonarStates()) {
    throw std::out_of_range("sonar state " + std::to_string(s.state) + " outside 0.." + std::to_string(space_.sonarStates() - 1));
  }
  if (c_.sync_tolerance > 0.0) {
    if (!newest_sonar_.isZero() && s.stamp < newest_sonar_) {
      ++counters_.out_of_order;
      return out;
    }
    newest_sonar_ = s.stamp;
    pending_sonar_.assign(1, s);
  } else {
    if (any_released_ && s.stamp < released_stamp_) {
      ++counters_.stale_messages;
      return out;
    }
    slots_[s.stamp].sonar.push_back(s);
  }
  pump(out);
  return out;
}

std::vector<AgentStep> PolicyAgent::addEpisode(const EpisodeInput& e) {
  std::vector<AgentStep> out;
  ++counters_.events;
  if (c_.sync_tolerance > 0.0) {
    // Real time: the episode ended at the last state seen.
    AgentStep st = makeStep(AgentStep::Role::kTerminal, e.stamp, last_state_ < 0 ? 0 : last_state_, last_vision_, last_sonar_);
    if (last_state_ >= 0) {
      terminal(st, e);
    } else {
      finishEpisode(e);
    }
    approx_end_pending_ = true;
    out.push_back(st);
    return out;
  }
  if (any_released_ && e.stamp < released_stamp_) {
    // Its terminal state was answered and newer states followed: the episode is over for the
    // robot, count it and start afresh at the next state.
    ++counters_.late_events;
    decision_.active = false;
    recovering_ = false;
    finishEpisode(e);
    return out;
  }
  if (any_released_ && e.stamp == released_stamp_ && released_as_ordinary_) {
    lateEvent(e, out);
    return out;
  }
  events_[e.stamp] = e;
  pump(out);
  return out;
}

void PolicyAgent::restartPairing() {
  slots_.clear();
  events_.clear();
  any_released_ = false;
  released_stamp_ = ros::Time();
  released_at_stamp_ = 0;
  released_as_ordinary_ = false;
  pending_vision_.clear();
  pending_sonar_.clear();
  newest_vision_ = newest_sonar_ = ros::Time();
  approx_end_pending_ = false;
  decision_.active = false;  // the episode in progress is abandoned without an update
  undo_ = Undo();
  recovering_ = false;
  episode_started_ = false;
  memory_.reset();
  ++counters_.clock_jumps;
}

// --- pairing ----------------------------------------------------------------------------------------------

void PolicyAgent::pump(std::vector<AgentStep>& out) {
  if (c_.sync_tolerance > 0.0) {
    if (pending_vision_.empty() || pending_sonar_.empty()) return;
    const VisionInput v = pending_vision_.front();
    const SonarInput s = pending_sonar_.front();
    const double dt = (v.stamp - s.stamp).toSec();
    if (std::abs(dt) > c_.sync_tolerance) {  // too far apart: drop the older half
      ++counters_.stale_messages;
      if (dt > 0) pending_sonar_.clear();
      else pending_vision_.clear();
      return;
    }
    pending_vision_.clear();
    pending_sonar_.clear();
    const ros::Time t = std::max(v.stamp, s.stamp);
    if (approx_end_pending_) memory_.reset();
    const int vis = visionState(v);
    AgentStep st = makeStep(AgentStep::Role::kDecide, t, space_.index(vis, s.state), vis, s);
    st.vision_stamp = v.stamp;
    any_released_ = true;
    released_stamp_ = t;
    ++counters_.states;
    if (approx_end_pending_) {
      approx_end_pending_ = false;
      first(st);
    } else {
      ordinary(st);
    }
    last_state_ = st.state;
    last_vision_ = vis;
    last_sonar_ = s;
    out.push_back(st);
    return;
  }
  while (true) {
    auto it = slots_.begin();
    for (; it != slots_.end(); ++it) {
      const Slot& s = it->second;
      if (s.released < std::min(s.vision.size(), s.sonar.size())) break;
    }
    if (it == slots_.end()) return;
    // Earlier stamps that never completed cannot complete any more (the robot moved on).
    for (auto j = slots_.begin(); j != it;) {
      const Slot& s = j->second;
      counters_.stale_messages += (s.vision.size() - std::min(s.vision.size(), s.released)) +
                                  (s.sonar.size() - std::min(s.sonar.size(), s.released));
      j = slots_.erase(j);
    }
    Slot& slot = it->second;
    const size_t k = slot.released++;
    release(it->first, k, slot.vision[k], slot.sonar[k], out);
  }
}

void PolicyAgent::release(const ros::Time& t, size_t k, const VisionInput& v, const SonarInput& s,
                          std::vector<AgentStep>& out) {
  if (!any_released_ || t != released_stamp_) {
    any_released_ = true;
    released_stamp_ = t;
    released_at_stamp_ = 0;
    released_as_ordinary_ = false;
    events_.erase(events_.begin(), events_.lower_bound(t));
  }
  if (released_at_stamp_ < 2) {
    released_vision_[released_at_stamp_] = v;
    released_sonar_[released_at_stamp_] = s;
  }
  ++released_at_stamp_;

  const auto ev = events_.find(t);
  const bool boundary = ev != events_.end();
  AgentStep::Role role;
  if (k == 0) role = boundary ? AgentStep::Role::kTerminal : AgentStep::Role::kDecide;
  else if (k == 1 && boundary) role = AgentStep::Role::kDecide;  // the next episode's first state
  else role = AgentStep::Role::kRepeat;

  if (boundary && k == 1) memory_.reset();
  const int vis = visionState(v);
  AgentStep st = makeStep(role, t, space_.index(vis, s.state), vis, s);
  st.vision_stamp = v.stamp;
  if (role == AgentStep::Role::kRepeat) {
    ++counters_.repeats;
    st.action = done_ ? -1 : last_action_;
    if (done_) st.role = AgentStep::Role::kIdle;
    out.push_back(st);
    return;
  }
  ++counters_.states;
  if (role == AgentStep::Role::kTerminal) {
    terminal(st, ev->second);
  } else if (boundary) {
    first(st);
  } else {
    ordinary(st);
    released_as_ordinary_ = true;
  }
  last_state_ = st.state;
  last_vision_ = vis;
  last_sonar_ = s;
  out.push_back(st);
}

void PolicyAgent::lateEvent(const EpisodeInput& e, std::vector<AgentStep>& out) {
  ++counters_.late_events;
  // Undo what answering the terminal state as an ordinary one did, and redo it as terminal.
  if (undo_.valid) {
    decision_ = undo_.decision;
    if (undo_.updated) {
      if (c_.learning.lambda > 0.0) {
        episode_transitions_.pop_back();
      } else {
        q_.set(undo_.s, undo_.a, undo_.old_q);
      }
      --visits_[static_cast<size_t>(undo_.s)];
      --counters_.updates;
    }
  }
  AgentStep st = makeStep(AgentStep::Role::kTerminal, released_stamp_, undo_.valid ? undo_.state : last_state_,
                          last_vision_, released_sonar_[0]);
  const int sent = undo_.valid ? undo_.sent : -1;
  terminal(st, e);
  out.push_back(st);
  // The robot already executes the command sent: it is the next episode's first decision.
  recovering_ = sent >= 0;
  recover_action_ = sent;
  events_[e.stamp] = e;
  released_as_ordinary_ = false;
  if (released_at_stamp_ >= 2) {  // the next episode's first state was already taken for a repetition
    memory_.reset();
    const int vis = visionState(released_vision_[1]);
    AgentStep f = makeStep(AgentStep::Role::kDecide, released_stamp_, space_.index(vis, released_sonar_[1].state), vis,
                           released_sonar_[1]);
    first(f);
    last_state_ = f.state;
    last_vision_ = vis;
    last_sonar_ = released_sonar_[1];
    out.push_back(f);
  }
}

// --- the decision structure of learning::runEpisode ---------------------------------------------------------

void PolicyAgent::startEpisode() {
  const uint64_t stream = c_.learn ? kStreamActions : kStreamEvaluation;
  rng_.seed(streamSeed(c_.seed, episode_, stream));
  temperature_ = c_.learn ? learning::scheduledTemperature(c_.learning.boltzmann, episode_) : c_.execute_temperature;
  controller_ = std::make_unique<learning::QController>(q_, c_.learning.boltzmann, temperature_);
  if (c_.learn) controller_->setVisits(&visits_);
  episode_transitions_.clear();
  episode_started_ = true;
}

void PolicyAgent::decide(AgentStep& step) {
  learning::Observation obs;
  obs.vision = step.vision;
  obs.sonar = step.sonar;
  obs.state = step.state;
  const int a = controller_->act(obs, rng_);
  decision_ = Decision{true, step.state, a, 0};
  step.role = AgentStep::Role::kDecide;
  step.action = a;
  step.periods = 0;
  const double ts = controller_->stateTemperature(step.state);
  step.temperature =
      ts > 0.0 ? learning::effectiveTemperature(c_.learning.boltzmann, ts, q_.row(step.state), q_.actions()) : 0.0;
  last_action_ = a;
  ++counters_.decisions;
}

void PolicyAgent::update(int s, int a, double reward, int s_next, bool terminal, int periods, Undo* undo) {
  if (!c_.learn || done_) return;
  if (undo) {
    undo->updated = true;
    undo->s = s;
    undo->a = a;
    undo->old_q = q_.q(s, a);
  }
  if (c_.learning.lambda > 0.0) {  // applied at the episode's end (finishEpisode), as learning::QLearner does
    episode_transitions_.push_back(learning::Transition{s, a, reward, s_next, terminal, periods});
  } else {
    q_.update(s, a, reward, s_next, terminal, c_.learning.alpha, learning::decisionDiscount(c_.learning, periods));
  }
  uint32_t& n = visits_[static_cast<size_t>(s)];  // decisions taken in s: the "visits" temperature schedule
  if (n < UINT32_MAX) ++n;
  ++counters_.updates;
  dirty_ = true;
}

void PolicyAgent::ordinary(AgentStep& step) {
  undo_ = Undo();
  undo_.valid = true;
  undo_.decision = decision_;
  undo_.state = step.state;
  if (done_) {
    step.role = AgentStep::Role::kIdle;
    return;
  }
  if (!episode_started_) startEpisode();
  if (recovering_) {  // a very late event left a command running: take it as this state's decision
    recovering_ = false;
    decision_ = Decision{true, step.state, recover_action_, 0};
  }
  if (decision_.active) {
    ++decision_.periods;
    if (learning::decisionHolds(c_.learning, space_, decision_.state, step.state, decision_.periods)) {
      step.role = AgentStep::Role::kHold;
      step.action = decision_.action;
      step.periods = decision_.periods;
      last_action_ = decision_.action;
      undo_.sent = decision_.action;
      return;
    }
    update(decision_.state, decision_.action, learning::decisionReward(c_.learning, sim::Outcome::None, decision_.periods),
           step.state, false, decision_.periods, &undo_);
  }
  decide(step);
  undo_.sent = step.action;
}

void PolicyAgent::terminal(AgentStep& step, const EpisodeInput& e) {
  undo_.valid = false;
  step.role = AgentStep::Role::kTerminal;
  step.outcome = e.outcome;
  step.episode = e.episode;
  step.action = -1;
  if (decision_.active && e.outcome != sim::Outcome::Reset && e.outcome != sim::Outcome::None) {
    ++decision_.periods;
    const bool end = c_.learning.terminalOutcome(e.outcome);
    update(decision_.state, decision_.action, learning::decisionReward(c_.learning, e.outcome, decision_.periods), step.state, end,
           decision_.periods, nullptr);
    step.periods = decision_.periods;
  }
  decision_.active = false;
  finishEpisode(e);
}

void PolicyAgent::first(AgentStep& step) {
  undo_.valid = false;
  if (done_) {
    step.role = AgentStep::Role::kIdle;
    return;
  }
  startEpisode();
  step.episode = episode_;
  if (recovering_) {
    recovering_ = false;
    decision_ = Decision{true, step.state, recover_action_, 0};
    step.role = AgentStep::Role::kIdle;  // the robot is already executing it
    step.action = recover_action_;
    return;
  }
  decide(step);
}

void PolicyAgent::finishEpisode(const EpisodeInput& e) {
  if (!episode_transitions_.empty()) {
    learning::applyLambdaReturns(q_, c_.learning, episode_transitions_);
    episode_transitions_.clear();
    dirty_ = true;
  }
  ++counters_.episodes;
  switch (e.outcome) {
    case sim::Outcome::Success: ++counters_.successes; break;
    case sim::Outcome::Collision: ++counters_.collisions; break;
    case sim::Outcome::Timeout: ++counters_.timeouts; break;
    default: ++counters_.resets; break;
  }
  outcomes_.push_back(static_cast<int>(e.outcome));
  if (e.outcome != sim::Outcome::Reset && e.outcome != sim::Outcome::None) {
    const bool success = e.outcome == sim::Outcome::Success;
    window_.push_back(success);
    window_successes_ += success;
    if (static_cast<int>(window_.size()) > c_.window) {
      window_successes_ -= window_.front();
      window_.pop_front();
    }
  }
  episode_ = e.episode + 1;
  episode_started_ = false;
  if (c_.learn) {
    if (c_.max_episodes > 0 && static_cast<long long>(counters_.episodes) >= c_.max_episodes) done_ = true;
    if (static_cast<int>(window_.size()) == c_.window && windowSuccess() > c_.target_success) done_ = true;
  }
}

// =========================================================================================================
// PolicyRos

namespace {

/** The node's own parameters and the trainer's, read and checked together. */
struct NodeParams {
  PolicyRosConfig& node;
  learning::TrainConfig& train;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    TrainParams t{train};
    t.visit(v);
  }
};

std::string stateLabel(const AgentStep& s, int first_near) {
  std::ostringstream os;
  os << vision::stateShortName(s.vision) << " | ";
  if (s.sonar < first_near) os << "far " << s.sonar;
  else os << "near 0x" << std::hex << std::setw(2) << std::setfill('0') << (s.sonar - first_near);
  return os.str();
}

const char* roleName(AgentStep::Role r) {
  switch (r) {
    case AgentStep::Role::kDecide: return "decide";
    case AgentStep::Role::kHold: return "hold";
    case AgentStep::Role::kTerminal: return "terminal";
    case AgentStep::Role::kRepeat: return "repeat";
    default: return "idle";
  }
}

}  // namespace

PolicyRos::PolicyRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), updater_(nh, nh_priv) {
  start_wall_ = ros::WallTime::now();
  // The policy first: the configuration it was trained under gives the learning/... defaults.
  std::string policy_dir;
  nh_priv_.getParam("policy", policy_dir);
  learning::Policy policy;
  const bool have_policy = !policy_dir.empty();
  bool have_record = false;
  if (have_policy) {
    policy = learning::loadPolicy(policy_dir, {vision::kNumVisionStates, 0});
    if (!policy.config_yaml.empty()) {
      setup_ = learning::trainSetupFromYaml(policy.config_yaml, policy_dir + "/config.yaml");
      train_ = setup_.train;
      have_record = true;
    }
  }
  NodeParams all{cfg_, train_};
  ros_params::load(nh_priv_, all);
  auto pname = [&](const std::string& n) { return "parameter '" + nh_priv_.resolveName(n) + "'"; };

  try {
    train_.learn.check();
  } catch (const ParamError& e) {
    throw ParamError(std::string(e.what()) + " (under " + nh_priv_.getNamespace() + "/learning/)");
  }
  const bool learn = cfg_.mode == "learn";
  if (!learn && cfg_.mode != "execute") throw ParamError(pname("mode") + " = '" + cfg_.mode + "' must be 'execute' or 'learn'");
  if (!learn && !have_policy) {
    throw ParamError(pname("policy") + " is empty: execute mode needs a policy directory (train one with "
                     "`./yamabico train --out DIR`, or use mode learn)");
  }
  if (learn) {
    if (cfg_.save_dir.empty()) throw ParamError(pname("save_dir") + " is empty: learn mode saves its table there");
    if (train_.batchSize() != 1) {
      throw ParamError(pname("batch") + " = " + std::to_string(train_.batch) + " with " + pname("workers") + " = " +
                       std::to_string(train_.workers) +
                       ": the graph updates after every episode, so the batch must be 1 (as in the trainer's online mode)");
    }
    if (train_.lem) {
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
  if (have_policy) {
    map_ = policy.map;
    if (!cfg_.map_file.empty()) {
      const sonar::KohonenMap m = sonar::loadSomMap(cfg_.map_file);
      if (sonar::somMapToString(m) != sonar::somMapToString(map_)) {
        throw learning::PolicyError(pname("map_file") + ": '" + cfg_.map_file + "' is not the map the policy '" +
                                    policy_dir + "' was learned with; run the quantizer with the policy's map");
      }
    }
  } else {
    if (cfg_.map_file.empty()) {
      throw ParamError(pname("map_file") + " is empty: a table learned from zero is saved with the quantizer's "
                       "Kohonen map; pass the map file the sonar_quantizer runs");
    }
    map_ = sonar::loadSomMap(cfg_.map_file);
  }
  sonar_states_ = map_.nodeCount() + sonar::kNearCodes;

  // What a saved policy records: the policy's record, or the package's files, with this node's values.
  if (!have_record && !cfg_.config_dir.empty()) {
    try {
      setup_ = learning::loadTrainSetup(cfg_.config_dir, cfg_.config_dir + "/train.yaml");
    } catch (const std::exception& e) {
      throw ParamError(pname("config_dir") + ": " + e.what());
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
  setup_.train = train_;

  AgentConfig ac;
  ac.learn = learn;
  ac.seed = static_cast<uint64_t>(train_.seed);
  ac.learning = train_.learn;
  ac.execute_temperature = cfg_.execute_temperature;
  ac.max_episodes = learn ? train_.max_episodes : 0;
  ac.window = train_.window;
  ac.target_success = learn ? train_.target_success : 1.0;
  ac.sync_tolerance = cfg_.sync_tolerance;
  ac.vision = setup_.tracker.state;
  learning::QTable q = have_policy ? policy.q
                                    : learning::QTable(vision::kNumVisionStates * sonar_states_, learning::kNumActions,
                                                       train_.learn.initial_q);
  agent_ = std::make_unique<PolicyAgent>(ac, std::move(q), sonar_states_);

  cmd_pub_ = nh_.advertise<WheelCommand>(names::kWheelCmd, 10);
  status_pub_ = nh_.advertise<PolicyStatus>(names::kPolicyStatus, 10);
  marker_pub_ = nh_.advertise<visualization_msgs::Marker>(names::kPolicyMarker, 10);
  updater_.setHardwareID("q_policy");
  freq_min_ = cfg_.min_rate;
  freq_max_ = cfg_.max_rate;
  state_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&freq_min_, &freq_max_, 0.1, 10), "state rate");
  updater_.add(*state_rate_);
  updater_.add("q_policy", this, &PolicyRos::diagnose);
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    checkClock();
    updater_.force_update();
  });
  latency_.size = obs_latency_.size = static_cast<size_t>(cfg_.latency_window);
  if (cfg_.sync_tolerance > 0.0 && cfg_.control_period > 0.0) {
    deadline_timer_ = nh_.createWallTimer(ros::WallDuration(cfg_.control_period), &PolicyRos::onDeadlineTimer, this);
    ROS_INFO("q_policy: a fresh state is due every %.3f s; without one: %s", cfg_.control_period,
             cfg_.on_missing_state.c_str());
  }
  if (learn && cfg_.save_period > 0.0) {
    save_timer_ = nh_.createWallTimer(ros::WallDuration(cfg_.save_period), [this](const ros::WallTimerEvent&) {
      if (agent_->dirty()) save();
    });
  }
  ROS_INFO("q_policy: %s mode, %s, %d x %d states (map %dx%d, %d nodes), seed %d%s", cfg_.mode.c_str(),
           have_policy ? ("policy '" + policy_dir + "'").c_str() : "table from zero", vision::kNumVisionStates,
           sonar_states_, map_.cols(), map_.rows(), map_.nodeCount(), train_.seed,
           learn ? (", saving to '" + cfg_.save_dir + "'").c_str() : "");
  // Last: in a nodelet manager the callbacks may start at once, on another thread.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  episode_sub_ = nh_.subscribe(names::kEpisode, 100, &PolicyRos::onEpisode, this, hints);
  obs_sub_ = nh_.subscribe(names::kTargetObservation, 100, &PolicyRos::onObservation, this, hints);
  sonar_sub_ = nh_.subscribe(names::kSonarState, 100, &PolicyRos::onSonarState, this, hints);
}

PolicyRos::~PolicyRos() {
  if (missed_periods_ > 0) {
    ROS_INFO("q_policy: %llu control periods without a fresh state (%llu stopped, %llu held)",
             static_cast<unsigned long long>(missed_periods_), static_cast<unsigned long long>(stopped_periods_),
             static_cast<unsigned long long>(held_periods_));
  }
}

void PolicyRos::LatencyWindow::add(double x) {
  if (ring.size() < size) {
    ring.push_back(x);
  } else {
    ring[next] = x;
    next = (next + 1) % ring.size();
  }
  ++total;
}

double PolicyRos::LatencyWindow::percentile(double p) const {
  if (ring.empty()) return 0.0;
  std::vector<double> v = ring;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::max(1.0, std::ceil(p * v.size()))) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void PolicyRos::checkClock() {
  if (!ros::Time::isSimTime() || finished_ || failed_) return;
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
  VisionInput v;
  v.stamp = msg->header.stamp;
  v.visible = msg->visible;
  v.cx_norm = msg->cx_norm;
  v.size_measure = msg->size_measure;
  v.state = msg->state;
  handle(agent_->addVision(v));
}

void PolicyRos::onSonarState(const SonarState::ConstPtr& msg) {
  if (finished_ || failed_) return;
  checkClock();
  last_input_wall_ = ros::WallTime::now();
  if (msg->state_count != sonar_states_) {
    ROS_FATAL("q_policy: the sonar_quantizer's map gives %u sonar states, this policy has %d (a %d-node map): run the "
              "quantizer with the policy's map (%s); stopping", msg->state_count, sonar_states_, map_.nodeCount(),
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
  SonarInput s;
  s.stamp = msg->header.stamp;
  s.state = msg->state;
  s.zone = msg->zone;
  handle(agent_->addSonar(s));
}

void PolicyRos::onEpisode(const EpisodeEvent::ConstPtr& msg) {
  if (finished_ || failed_) return;
  checkClock();
  if (msg->outcome > static_cast<uint8_t>(sim::Outcome::Reset)) {
    ROS_WARN_THROTTLE(1.0, "q_policy: dropped an episode event with outcome %u", msg->outcome);
    return;
  }
  EpisodeRecord r;
  r.steps = msg->steps;
  r.distance = std::hypot(msg->scenario.target_x - msg->scenario.robot.x, msg->scenario.target_y - msg->scenario.robot.y);
  records_[msg->episode] = r;
  EpisodeInput e;
  e.stamp = msg->header.stamp;
  e.episode = msg->episode;
  e.outcome = static_cast<sim::Outcome>(msg->outcome);
  const uint64_t late = agent_->counters().late_events;
  handle(agent_->addEpisode(e));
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
        publishCommand(st.action, st.stamp, st.vision_stamp);
        break;
      case AgentStep::Role::kRepeat:
        if (st.action >= 0 && st.stamp == last_cmd_stamp_ &&
            (ros::WallTime::now() - last_cmd_wall_).toSec() >= cfg_.resend_after) {
          ++resends_;
          publishCommand(st.action, st.stamp);
        }
        break;
      default:
        break;
    }
    if (st.role == AgentStep::Role::kTerminal) {
      CurveRow row;
      row.episode = st.episode;
      row.outcome = static_cast<int>(st.outcome);
      const auto r = records_.find(st.episode);
      if (r != records_.end()) {
        row.steps = static_cast<int>(r->second.steps);
        row.distance = r->second.distance;
        records_.erase(records_.begin(), std::next(r));
      }
      row.decisions = static_cast<long long>(agent_->counters().decisions) - decisions_at_start_;
      decisions_at_start_ = static_cast<long long>(agent_->counters().decisions);
      row.temperature = agent_->scheduledTemperature();
      row.window_success = agent_->windowSuccess();
      row.wall_s = (ros::WallTime::now() - start_wall_).toSec();
      curve_.push_back(row);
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
  const learning::QTable& q = agent_->table();
  const AgentCounters& c = agent_->counters();
  if (status_pub_.getNumSubscribers() > 0) {
    PolicyStatus m;
    m.header.stamp = st.stamp;
    m.header.frame_id = names::kBaseFrame;
    m.mode = cfg_.mode;
    m.role = roleName(st.role);
    m.state = static_cast<uint16_t>(st.state);
    m.state_count = static_cast<uint16_t>(agent_->space().size());
    m.vision_state = static_cast<uint8_t>(st.vision);
    m.vision_state_name = vision::stateName(st.vision);
    m.sonar_state = static_cast<uint16_t>(st.sonar);
    m.sonar_zone = static_cast<uint8_t>(st.sonar_zone);
    m.action = static_cast<int8_t>(st.action);
    m.action_name = st.action >= 0 ? learning::actionName(st.action) : "";
    m.periods = static_cast<uint16_t>(std::min(st.periods, 65535));
    for (int a = 0; a < learning::kNumActions; ++a) {
      m.q[a] = q.q(st.state, a);
      m.allowed[a] = q.allowed(a);
    }
    m.temperature = st.temperature;
    m.episode = st.episode;
    m.outcome = st.role == AgentStep::Role::kTerminal ? sim::outcomeName(st.outcome) : "";
    m.episodes = static_cast<uint32_t>(c.episodes);
    m.successes = static_cast<uint32_t>(c.successes);
    m.success_rate = agent_->windowSuccess();
    m.window = static_cast<uint32_t>(agent_->windowSize());
    m.success_rate_total = c.episodes > c.resets ? static_cast<double>(c.successes) / static_cast<double>(c.episodes - c.resets) : 0.0;
    m.decisions = c.decisions;
    m.updates = c.updates;
    m.late_episode_events = static_cast<uint32_t>(c.late_events);
    status_pub_.publish(m);
  }
  if (marker_pub_.getNumSubscribers() > 0) {
    visualization_msgs::Marker mk;
    mk.header.stamp = st.stamp;
    mk.header.frame_id = names::kBaseFrame;
    mk.ns = "q_policy";
    mk.id = 0;
    mk.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.position.z = cfg_.marker_height;
    mk.pose.orientation.w = 1.0;
    mk.scale.z = 0.12;
    mk.color.r = mk.color.g = mk.color.b = 1.0f;
    mk.color.a = 1.0f;
    std::ostringstream os;
    os.setf(std::ios::fixed);
    os << stateLabel(st, map_.nodeCount()) << "\n";
    if (st.role == AgentStep::Role::kTerminal) {
      os << sim::outcomeName(st.outcome);
    } else if (st.action >= 0) {
      os << learning::actionName(st.action) << (st.role == AgentStep::Role::kHold ? " (held)" : "") << "  Q "
         << std::setprecision(3) << q.q(st.state, st.action);
    }
    if (st.state >= 0 && st.state < q.states()) {  // the 9 values, in the action order of the legend; "-": masked
      os << "\nQ";
      for (int b = 0; b < q.actions(); ++b) {
        if (q.allowed(b)) {
          os << " " << std::setprecision(2) << q.q(st.state, b);
        } else {
          os << " -";
        }
      }
    }
    os << "\n" << cfg_.mode << "  T " << std::setprecision(3) << st.temperature << "  ep " << st.episode << "  "
       << std::setprecision(0) << 100.0 * agent_->windowSuccess() << " %";
    mk.text = os.str();
    marker_pub_.publish(mk);
  }
}

void PolicyRos::finish() {
  finished_ = true;
  const AgentCounters& c = agent_->counters();
  ROS_INFO("q_policy: done after %llu episodes (success %.1f %% over the last %d); saving to '%s'",
           static_cast<unsigned long long>(c.episodes), 100.0 * agent_->windowSuccess(), agent_->windowSize(),
           cfg_.save_dir.c_str());
  save();
  if (cfg_.shutdown_when_done) ros::shutdown();
}

std::string PolicyRos::summaryJson() const {
  const AgentCounters& c = agent_->counters();
  nlohmann::json j{{"source", "q_policy"},
                   {"mode", cfg_.mode},
                   {"start_policy", cfg_.policy},
                   {"episodes", c.episodes},
                   {"successes", c.successes},
                   {"collisions", c.collisions},
                   {"timeouts", c.timeouts},
                   {"resets", c.resets},
                   {"success_rate", agent_->windowSuccess()},
                   {"window", agent_->windowSize()},
                   {"decisions", c.decisions},
                   {"updates", c.updates},
                   {"late_episode_events", c.late_events},
                   {"stale_messages", c.stale_messages},
                   {"reached_target", agent_->done() && agent_->windowSize() == train_.window &&
                                          agent_->windowSuccess() > train_.target_success},
                   {"seed", train_.seed},
                   {"wall_s", (ros::WallTime::now() - start_wall_).toSec()}};
  return j.dump(2) + "\n";
}

std::string PolicyRos::curveCsv() const {
  std::ostringstream csv;
  csv << "episode,full_task,start_distance,outcome,steps,decisions,temperature,window_success,wall_s\n";
  for (const CurveRow& p : curve_) {
    csv << p.episode << ",1," << std::setprecision(4) << p.distance << "," << p.outcome << "," << p.steps << ","
        << p.decisions << "," << p.temperature << "," << p.window_success << "," << std::setprecision(6) << p.wall_s
        << "\n";
  }
  return csv.str();
}

bool PolicyRos::save() {
  if (cfg_.mode != "learn") return false;
  if (saved_ && !agent_->dirty() && curve_.size() == saved_curve_rows_) return true;
  try {
    makeDirectories(cfg_.save_dir);
    writeFileAtomically(cfg_.save_dir + "/learning_curve.csv", curveCsv());
    learning::savePolicy(cfg_.save_dir, agent_->table(), map_, vision::kNumVisionStates,
                         learning::trainSetupToYaml(setup_), summaryJson());
    agent_->clearDirty();
    saved_ = true;
    saved_curve_rows_ = curve_.size();
    ROS_INFO("q_policy: saved the table (%llu updates, %llu episodes) to '%s'",
             static_cast<unsigned long long>(agent_->counters().updates),
             static_cast<unsigned long long>(agent_->counters().episodes), cfg_.save_dir.c_str());
    return true;
  } catch (const std::exception& e) {
    ROS_ERROR("q_policy: could not save the table to '%s': %s", cfg_.save_dir.c_str(), e.what());
    return false;
  }
}

void PolicyRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const AgentCounters& c = agent_->counters();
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
  stat.add("episode in progress", agent_->episode());
  stat.add("episode events received", c.events);
  stat.add("episodes", c.episodes);
  stat.add("success rate [%] (last episodes)", 100.0 * agent_->windowSuccess());
  stat.add("episodes in the success window", agent_->windowSize());
  stat.add("successes / collisions / timeouts / resets",
           std::to_string(c.successes) + " / " + std::to_string(c.collisions) + " / " + std::to_string(c.timeouts) +
               " / " + std::to_string(c.resets));
  stat.add("temperature (schedule)", agent_->scheduledTemperature());
  stat.add("states", c.states);
  stat.add("decisions", c.decisions);
  stat.add("Q updates", c.updates);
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

// ---------------------------------------------------------------------------------------------------------
// Nodelet: the same wrapper inside a nodelet manager (with the simulator, tracker and quantizer:
// launch/sim_nodelets.launch). Its callbacks run one at a time (the nodelet's own queue). In learn
// mode the table is saved when the nodelet is unloaded; shutdown_when_done and a quantizer with
// another map end the whole manager, as they end the node.

class QPolicyNodelet : public WrapperNodelet<PolicyRos> {
 public:
  ~QPolicyNodelet() override {
    if (wrapper()) wrapper()->save();  // learn mode: the table as it is when the nodelet is unloaded
  }
};

}  // namespace yamabico_rl

PLUGINLIB_EXPORT_CLASS(yamabico_rl::QPolicyNodelet, nodelet::Nodelet)
