#include "yamabico_rl/learning/online_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "yamabico_rl/common/seeds.h"

namespace yamabico_rl {
namespace learning {

const char* roleName(AgentStep::Role r) {
  switch (r) {
    case AgentStep::Role::kDecide: return "decide";
    case AgentStep::Role::kHold: return "hold";
    case AgentStep::Role::kTerminal: return "terminal";
    case AgentStep::Role::kRepeat: return "repeat";
    default: return "idle";
  }
}

OnlineAgent::OnlineAgent(const OnlineAgentConfig& config, std::unique_ptr<Policy> policy, int sonar_states)
    : c_(config),
      policy_(std::move(policy)),
      space_(vision::kNumVisionStates, sonar_states),
      memory_(config.vision),
      loop_(config.learning, space_),
      log_(config.window, config.learn ? config.target_success : 1.0, config.learn ? config.max_episodes : 0) {
  if (!policy_) throw std::invalid_argument("OnlineAgent: no policy");
  c_.learning.check();
  if (c_.learn && !policy_->learnsOnline()) {
    throw std::invalid_argument("a " + policy_->kind() + " policy does not learn online: run it in execute mode (train it "
                                "with ./yamabico train --learner " + policy_->kind() + ")");
  }
  policy_->configure(c_.learning);
  policy_->checkFits(space_);
  temperature_ = c_.learn ? 0.0 : c_.execute_temperature;
}

std::vector<int> OnlineAgent::outcomes() const {
  std::vector<int> o;
  o.reserve(log_.curve().size());
  for (const CurvePoint& p : log_.curve()) o.push_back(p.outcome);
  return o;
}

int OnlineAgent::visionState(const VisionInput& v) {
  const int mine = memory_.update(v.visible, v.cx_norm, v.size_measure);
  if (v.visible) return vision::isSeenState(v.state) ? v.state : mine;
  if (vision::validState(v.state) && v.state != mine) ++counters_.lost_side_disagreements;
  return mine;
}

AgentStep OnlineAgent::makeStep(AgentStep::Role role, Stamp t, int state, int vision, const SonarInput& s) const {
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

Observation OnlineAgent::observation(const AgentStep& step) const {
  Observation o;
  o.vision = step.vision;
  o.sonar = step.sonar;
  o.state = step.state;
  o.detection = current_vision_.detection;
  o.detection.visible = current_vision_.visible;
  o.detection.cx_norm = current_vision_.cx_norm;
  o.detection.size_measure = current_vision_.size_measure;
  o.front_ranges = current_sonar_.front_ranges;
  return o;
}

// --- input ------------------------------------------------------------------------------------------------

std::vector<AgentStep> OnlineAgent::addVision(const VisionInput& v) {
  std::vector<AgentStep> out;
  if (c_.sync_tolerance > 0.0) {
    if (newest_vision_ != 0 && v.stamp < newest_vision_) {  // out of order: an older frame than one already seen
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

std::vector<AgentStep> OnlineAgent::addSonar(const SonarInput& s) {
  std::vector<AgentStep> out;
  if (s.state < 0 || s.state >= space_.sonarStates()) {
    throw std::out_of_range("sonar state " + std::to_string(s.state) + " outside 0.." + std::to_string(space_.sonarStates() - 1));
  }
  if (c_.sync_tolerance > 0.0) {
    if (newest_sonar_ != 0 && s.stamp < newest_sonar_) {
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

std::vector<AgentStep> OnlineAgent::addEpisode(const EpisodeInput& e) {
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
    loop_.abandon();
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

void OnlineAgent::restartPairing() {
  slots_.clear();
  events_.clear();
  any_released_ = false;
  released_stamp_ = 0;
  released_at_stamp_ = 0;
  released_as_ordinary_ = false;
  pending_vision_.clear();
  pending_sonar_.clear();
  newest_vision_ = newest_sonar_ = 0;
  approx_end_pending_ = false;
  loop_.abandon();  // the episode in progress is abandoned without an update
  undo_ = Undo();
  recovering_ = false;
  episode_started_ = false;
  memory_.reset();
  ++counters_.clock_jumps;
}

// --- pairing ----------------------------------------------------------------------------------------------

void OnlineAgent::pump(std::vector<AgentStep>& out) {
  if (c_.sync_tolerance > 0.0) {
    if (pending_vision_.empty() || pending_sonar_.empty()) return;
    const VisionInput v = pending_vision_.front();
    const SonarInput s = pending_sonar_.front();
    const double dt = stampSeconds(v.stamp - s.stamp);
    if (std::abs(dt) > c_.sync_tolerance) {  // too far apart: drop the older half
      ++counters_.stale_messages;
      if (dt > 0) pending_sonar_.clear();
      else pending_vision_.clear();
      return;
    }
    pending_vision_.clear();
    pending_sonar_.clear();
    const Stamp t = std::max(v.stamp, s.stamp);
    if (approx_end_pending_) memory_.reset();
    const int vis = visionState(v);
    AgentStep st = makeStep(AgentStep::Role::kDecide, t, space_.index(vis, s.state), vis, s);
    st.vision_stamp = v.stamp;
    any_released_ = true;
    released_stamp_ = t;
    ++counters_.states;
    current_vision_ = v;
    current_sonar_ = s;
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

void OnlineAgent::release(Stamp t, size_t k, const VisionInput& v, const SonarInput& s,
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
  current_vision_ = v;
  current_sonar_ = s;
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

void OnlineAgent::lateEvent(const EpisodeInput& e, std::vector<AgentStep>& out) {
  ++counters_.late_events;
  // Undo what answering the terminal state as an ordinary one did, and redo it as terminal.
  if (undo_.valid) {
    loop_.rewind(undo_.mark);
    if (undo_.learned) {
      policy_->retractLast();
      --counters_.updates;
    }
  }
  AgentStep st = makeStep(AgentStep::Role::kTerminal, released_stamp_, undo_.valid ? undo_.state : last_state_,
                          last_vision_, released_sonar_[0]);
  const int sent = undo_.valid ? undo_.sent : -1;
  current_vision_ = released_vision_[0];
  current_sonar_ = released_sonar_[0];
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
    current_vision_ = released_vision_[1];
    current_sonar_ = released_sonar_[1];
    first(f);
    last_state_ = f.state;
    last_vision_ = vis;
    last_sonar_ = released_sonar_[1];
    out.push_back(f);
  }
}

// --- the decision structure: learning::DecisionLoop, as runEpisode runs it -----------------------------------

void OnlineAgent::startEpisode() {
  const uint64_t stream = c_.learn ? kStreamActions : kStreamEvaluation;
  rng_.seed(streamSeed(c_.seed, episode_, stream));
  ActingMode mode;
  mode.explore = c_.learn;
  mode.temperature = c_.execute_temperature;
  mode.episode = episode_;
  controller_ = policy_->controller(mode);
  controller_->reset();
  loop_.begin(*controller_, rng_, [this](const Transition& tr) { onTransition(tr); });
  exploration_sum_ = 0.0;
  exploration_n_ = 0;
  episode_started_ = true;
}

void OnlineAgent::onTransition(const Transition& tr) {
  exploration_sum_ += controller_->exploration();
  ++exploration_n_;
  if (!c_.learn || done_) return;
  policy_->learn(tr);
  learned_ = true;
  ++counters_.updates;
  dirty_ = true;
}

void OnlineAgent::decide(AgentStep& step, const DecisionLoop::Step& st) {
  step.role = AgentStep::Role::kDecide;
  step.action = st.action;
  step.periods = 0;
  step.temperature = temperature_ = controller_->exploration();
  last_action_ = st.action;
  ++counters_.decisions;
}

void OnlineAgent::ordinary(AgentStep& step) {
  undo_ = Undo();
  undo_.valid = true;
  undo_.state = step.state;
  if (done_) {
    undo_.mark = loop_.mark();
    step.role = AgentStep::Role::kIdle;
    return;
  }
  if (!episode_started_) startEpisode();
  undo_.mark = loop_.mark();
  const Observation obs = observation(step);
  if (recovering_) {  // a very late event left a command running: take it as this state's decision
    recovering_ = false;
    loop_.adopt(obs, recover_action_);
  }
  learned_ = false;
  const DecisionLoop::Step st = loop_.step(obs);
  undo_.learned = learned_;
  if (!st.decided) {
    step.role = AgentStep::Role::kHold;
    step.action = st.action;
    step.periods = st.periods;
    last_action_ = st.action;
    undo_.sent = st.action;
    return;
  }
  decide(step, st);
  undo_.sent = step.action;
}

void OnlineAgent::terminal(AgentStep& step, const EpisodeInput& e) {
  undo_.valid = false;
  step.role = AgentStep::Role::kTerminal;
  step.outcome = e.outcome;
  step.episode = e.episode;
  step.action = -1;
  if (loop_.end(observation(step), e.outcome)) step.periods = loop_.decision().periods;
  finishEpisode(e);
}

void OnlineAgent::first(AgentStep& step) {
  undo_.valid = false;
  if (done_) {
    step.role = AgentStep::Role::kIdle;
    return;
  }
  startEpisode();
  step.episode = episode_;
  const Observation obs = observation(step);
  if (recovering_) {
    recovering_ = false;
    loop_.adopt(obs, recover_action_);
    step.role = AgentStep::Role::kIdle;  // the robot is already executing it
    step.action = recover_action_;
    return;
  }
  decide(step, loop_.step(obs));
}

void OnlineAgent::finishEpisode(const EpisodeInput& e) {
  if (c_.learn && !done_ && episode_started_ && !loop_.transitions().empty()) {
    policy_->endEpisode(loop_.transitions());
    dirty_ = true;
  }
  CurvePoint p;
  p.episode = e.episode;
  p.full_task = true;
  p.start_distance = e.start_distance;
  p.outcome = static_cast<int>(e.outcome);
  p.steps = e.steps;
  p.decisions = static_cast<long long>(counters_.decisions) - decisions_at_episode_start_;
  decisions_at_episode_start_ = static_cast<long long>(counters_.decisions);
  p.temperature = exploration_n_ > 0 ? exploration_sum_ / exploration_n_ : temperature_;
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  log_.add(p, e.outcome != sim::Outcome::Reset && e.outcome != sim::Outcome::None);
  episode_ = e.episode + 1;
  episode_started_ = false;
  exploration_sum_ = 0.0;
  exploration_n_ = 0;
  if (c_.learn && log_.done()) done_ = true;
}

}  // namespace learning
}  // namespace yamabico_rl
