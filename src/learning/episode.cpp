#include "yamabico_rl/learning/episode.h"

#include <algorithm>
#include <cmath>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace learning {

void LearnConfig::check() const {
  if (repeat_scope != "state" && repeat_scope != "vision_zone") {
    throw ParamError("parameter 'repeat_scope' = '" + repeat_scope + "' is neither 'state' nor 'vision_zone'");
  }
  boltzmann.check();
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
  const double t = effectiveTemperature(boltzmann_, ts, row, q_.actions());
  return boltzmannSample(row, q_.actions(), t, rng);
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

void QLearner::lambdaReturns(const std::vector<Transition>& episode) {
  const size_t n = episode.size();
  std::vector<double> target(n);
  double g_next = 0.0;
  for (size_t i = n; i-- > 0;) {
    const Transition& tr = episode[i];
    const double disc = decisionDiscount(c_, tr.periods);
    double g;
    if (i + 1 == n) {
      g = tr.reward + (tr.terminal ? 0.0 : disc * q_.maxQ(tr.next_state));
    } else {
      const Transition& nx = episode[i + 1];
      g = tr.reward + disc * ((1.0 - c_.lambda) * q_.q(nx.state, nx.action) + c_.lambda * g_next);
    }
    target[i] = g;
    g_next = g;
  }
  // The update counts already include this episode's decisions: a pair's k-th occurrence from the
  // end uses the rate of its (n - k)-th update.
  std::vector<std::uint32_t> seen(updates_.size(), 0);
  for (size_t i = n; i-- > 0;) {
    const Transition& tr = episode[i];
    const size_t k = static_cast<size_t>(tr.state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(tr.action);
    const std::uint32_t before = updates_[k] > seen[k] ? updates_[k] - seen[k] - 1 : 0;
    ++seen[k];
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
    tr.terminal = r.outcome == sim::Outcome::Success || r.outcome == sim::Outcome::Collision;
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
