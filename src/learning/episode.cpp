#include "yamabico_rl/learning/episode.h"

#include <cmath>

namespace yamabico_rl {
namespace learning {

int QController::act(const Observation& obs, std::mt19937_64& rng) {
  if (temperature_ <= 0.0) return q_.greedy(obs.state, &rng);
  const double* row = q_.row(obs.state);
  const double t = effectiveTemperature(boltzmann_, temperature_, row, q_.actions());
  return boltzmannSample(row, q_.actions(), t, rng);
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
    } while (learn.repeat_until_change && r.outcome == sim::Outcome::None && next == state &&
             tr.periods < learn.max_repeat);
    ++res.decisions;
    tr.next_state = next;
    tr.reward = decisionReward(learn, r.outcome, tr.periods);
    tr.terminal = r.outcome == sim::Outcome::Success || r.outcome == sim::Outcome::Collision;
    if (on_transition) on_transition(tr);
    state = next;
    if (r.outcome != sim::Outcome::None) {
      res.outcome = r.outcome;
      break;
    }
  }
  res.steps = world.steps();
  return res;
}


}  // namespace learning
}  // namespace yamabico_rl
