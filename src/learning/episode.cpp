#include "yamabico_rl/learning/episode.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace learning {

void LearnConfig::check() const {
  if (repeat_scope != "state" && repeat_scope != "vision_zone") {
    throw ParamError("parameter 'repeat_scope' = '" + repeat_scope + "' is neither 'state' nor 'vision_zone'");
  }
  boltzmann.check();
}

unsigned LearnConfig::actionMask() const {
  unsigned mask = (1u << kNumActions) - 1u;
  if (!reverse_actions) {
    for (int a = 0; a < kNumActions; ++a) {
      const sim::WheelLevels w = actionLevels(a);
      // backwards: one wheel backwards and the other not forwards (a turn in place, Bw/Fw or Fw/Bw, stays)
      if ((w.left < 0 && w.right <= 0) || (w.right < 0 && w.left <= 0)) mask &= ~(1u << a);
    }
  }
  return mask;
}

bool LearnConfig::terminalOutcome(sim::Outcome outcome) const {
  return outcome == sim::Outcome::Success || outcome == sim::Outcome::Collision ||
         (timeout_terminal && outcome == sim::Outcome::Timeout);
}

double QController::stateTemperature(int s) const {
  if (temperature_ <= 0.0) return 0.0;
  if (visits_ && boltzmann_.perState()) return scheduledTemperature(boltzmann_, (*visits_)[static_cast<size_t>(s)]);
  return temperature_;
}

int QController::act(const Observation& obs, std::mt19937_64& rng) {
  const double ts = stateTemperature(obs.state);
  if (ts <= 0.0) return q_.greedy(obs.state, &rng);
  const double* row = q_.row(obs.state);
  if (q_.allAllowed()) {
    const double t = effectiveTemperature(boltzmann_, ts, row, q_.actions());
    return boltzmannSample(row, q_.actions(), t, rng);
  }
  double values[kNumActions];
  int actions[kNumActions];
  int n = 0;
  for (int a = 0; a < q_.actions() && n < kNumActions; ++a) {
    if (q_.allowed(a)) {
      values[n] = row[a];
      actions[n++] = a;
    }
  }
  const double t = effectiveTemperature(boltzmann_, ts, values, n);
  return actions[boltzmannSample(values, n, t, rng)];
}

bool decisionHolds(const LearnConfig& c, const StateSpace& space, int decision_state, int state, int periods) {
  if (!c.repeat_until_change || periods >= c.max_repeat) return false;
  if (state == decision_state) return true;
  if (c.repeat_scope != "vision_zone") return false;
  int v0, s0, v1, s1;
  space.split(decision_state, v0, s0);
  space.split(state, v1, s1);
  const int far_states = space.sonarStates() - sonar::kNearCodes;  // far-zone states come first
  return v0 == v1 && s0 < far_states && s1 < far_states;
}

double learningRate(const LearnConfig& c, std::uint64_t updates) {
  if (c.alpha_min <= 0.0) return c.alpha;
  return std::max(c.alpha_min, std::min(c.alpha, 1.0 / (static_cast<double>(updates) + 1.0)));
}

QLearner::QLearner(QTable& q, const LearnConfig& c)
    : q_(q), c_(c), visits_(static_cast<size_t>(q.states()), 0),
      updates_(static_cast<size_t>(q.states()) * static_cast<size_t>(q.actions()), 0) {}

void QLearner::apply(const Transition& tr, double alpha) {
  q_.update(tr.state, tr.action, tr.reward, tr.next_state, tr.terminal, alpha, decisionDiscount(c_, tr.periods));
}

void QLearner::update(const Transition& tr) {
  std::uint32_t& n = updates_[static_cast<size_t>(tr.state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(tr.action)];
  if (c_.lambda <= 0.0) apply(tr, learningRate(c_, n));
  if (n < UINT32_MAX) ++n;
  std::uint32_t& v = visits_[static_cast<size_t>(tr.state)];
  if (v < UINT32_MAX) ++v;
}

std::vector<double> lambdaTargets(const QTable& q, const LearnConfig& c, const std::vector<Transition>& episode) {
  const size_t n = episode.size();
  std::vector<double> target(n);
  double g_next = 0.0;
  for (size_t i = n; i-- > 0;) {
    const Transition& tr = episode[i];
    const double disc = decisionDiscount(c, tr.periods);
    double g;
    if (i + 1 == n) {
      g = tr.reward + (tr.terminal ? 0.0 : disc * q.maxQ(tr.next_state));
    } else {
      const Transition& nx = episode[i + 1];
      g = tr.reward + disc * ((1.0 - c.lambda) * q.q(nx.state, nx.action) + c.lambda * g_next);
    }
    target[i] = g;
    g_next = g;
  }
  return target;
}

void applyLambdaReturns(QTable& q, const LearnConfig& c, const std::vector<Transition>& episode) {
  const std::vector<double> target = lambdaTargets(q, c, episode);
  for (size_t i = episode.size(); i-- > 0;) {
    const Transition& tr = episode[i];
    q.set(tr.state, tr.action, (1.0 - c.alpha) * q.q(tr.state, tr.action) + c.alpha * target[i]);
  }
}

void QLearner::lambdaReturns(const std::vector<Transition>& episode) {
  if (c_.alpha_min <= 0.0) {  // a constant rate
    applyLambdaReturns(q_, c_, episode);
    return;
  }
  const std::vector<double> target = lambdaTargets(q_, c_, episode);
  // The update counts already include this episode's decisions: a pair's k-th occurrence from the
  // end uses the rate of its (n - k)-th update. Counted in a small map over the episode's pairs.
  std::unordered_map<size_t, std::uint32_t> seen;
  for (size_t i = episode.size(); i-- > 0;) {
    const Transition& tr = episode[i];
    const size_t k = static_cast<size_t>(tr.state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(tr.action);
    std::uint32_t& sk = seen[k];
    const std::uint32_t before = updates_[k] > sk ? updates_[k] - sk - 1 : 0;
    ++sk;
    const double alpha = learningRate(c_, before);
    q_.set(tr.state, tr.action, (1.0 - alpha) * q_.q(tr.state, tr.action) + alpha * target[i]);
  }
}

void QLearner::endEpisode(const std::vector<Transition>& episode) {
  if (c_.lambda > 0.0) lambdaReturns(episode);
  if (c_.replay_episodes <= 0) return;
  memory_.push_back(episode);
  while (static_cast<int>(memory_.size()) > c_.replay_episodes) memory_.pop_front();
  for (auto ep = memory_.rbegin(); ep != memory_.rend(); ++ep) {
    for (auto it = ep->rbegin(); it != ep->rend(); ++it) {
      const std::uint32_t n = updates_[static_cast<size_t>(it->state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(it->action)];
      apply(*it, learningRate(c_, n > 0 ? n - 1 : 0));
    }
  }
}

double decisionDiscount(const LearnConfig& c, int periods) {
  return c.discount_per_period ? std::pow(c.gamma, periods) : c.gamma;
}

double decisionReward(const LearnConfig& c, sim::Outcome outcome, int periods) {
  const double time = c.step_reward * periods;
  if (outcome == sim::Outcome::Success) return 1.0 + time;
  if (outcome == sim::Outcome::Collision) return c.collision_reward + time;
  return time;
}

EpisodeResult runEpisode(sim::World& world, Perception& perception, const sim::Scenario& scenario,
                         Controller& controller, std::mt19937_64& rng, const LearnConfig& learn,
                         const std::function<void(const Transition&)>& on_transition) {
  world.reset(scenario);
  perception.reset();
  controller.reset();
  EpisodeResult res;
  const sim::SimConfig& c = world.config();
  res.shortest = std::max(1e-6, std::hypot(scenario.target_x - scenario.robot.x, scenario.target_y - scenario.robot.y) -
                                    c.field.target_diameter / 2 - c.robot.length / 2);
  int state = perception.observe(world).state;
  sim::Pose2D last = world.robotPose();
  while (true) {
    const int action = controller.act(perception.last(), rng);
    const sim::WheelLevels levels = actionLevels(action);
    Transition tr;
    tr.state = state;
    tr.action = action;
    tr.periods = 0;
    sim::StepResult r;
    int next = state;
    do {
      r = world.step(levels);
      ++tr.periods;
      const sim::Pose2D p = world.robotPose();
      res.path_length += std::hypot(p.x - last.x, p.y - last.y);
      last = p;
      next = perception.observe(world).state;
    } while (r.outcome == sim::Outcome::None && decisionHolds(learn, perception.space(), state, next, tr.periods));
    ++res.decisions;
    tr.next_state = next;
    tr.reward = decisionReward(learn, r.outcome, tr.periods);
    tr.terminal = learn.terminalOutcome(r.outcome);
    if (on_transition) on_transition(tr);
    state = next;
    if (r.outcome != sim::Outcome::None) {
      res.outcome = r.outcome;
      res.touched_wall = r.touched_wall;
      res.touched_obstacle = r.touched_obstacle;
      break;
    }
  }
  res.steps = world.steps();
  return res;
}


}  // namespace learning
}  // namespace yamabico_rl
