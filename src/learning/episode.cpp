#include "yamabico_rl/learning/episode.h"

#include <algorithm>
#include <cmath>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/learning/decision_loop.h"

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
  DecisionLoop loop(learn, perception.space());
  loop.begin(controller, rng, on_transition);
  int action = loop.step(perception.observe(world)).action;
  sim::Pose2D last = world.robotPose();
  while (true) {
    const sim::StepResult r = world.step(actionLevels(action));
    const sim::Pose2D p = world.robotPose();
    res.path_length += std::hypot(p.x - last.x, p.y - last.y);
    last = p;
    const Observation& obs = perception.observe(world);
    if (r.outcome != sim::Outcome::None) {
      loop.end(obs, r.outcome);
      res.outcome = r.outcome;
      res.touched_wall = r.touched_wall;
      res.touched_obstacle = r.touched_obstacle;
      break;
    }
    action = loop.step(obs).action;
  }
  res.decisions = static_cast<int>(loop.decisions());
  res.steps = world.steps();
  return res;
}

}  // namespace learning
}  // namespace yamabico_rl
