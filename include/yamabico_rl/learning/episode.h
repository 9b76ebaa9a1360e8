#pragma once
/**
 * @file episode.h
 * @brief One episode of the task on the core objects, with a pluggable controller: the learner
 * (Boltzmann or greedy over a Q table), or the hand-written baseline.
 *
 * A decision picks an action in the current combined state. With `repeat_until_change` (Asada's
 * action repetition) the action is held, control period after control period, until the state
 * changes, the episode ends or max_repeat periods passed; the decision then lasts k periods. What
 * counts as a change is `repeat_scope`: "state", any change of the combined state; "vision_zone" (the
 * default), a change of the vision state, of the sonar zone, or of the near-zone code; moving from one
 * far-zone map node to another alone does not end the decision (decisionHolds()). The
 * Q update of a decision is
 *   Q(s,a) <- (1 - alpha) Q(s,a) + alpha (r + g max_a' Q(s',a')),  g = gamma^k (discount_per_period)
 * or gamma (per decision); r = 1 on reaching the target, collision_reward on a collision, 0 otherwise,
 * plus step_reward per control period (0 in the paper). The learning rate is `alpha`, or with
 * alpha_min > 0 the sample-average rate max(alpha_min, min(alpha, 1 / (n + 1))) of the n-th update
 * of that (s, a) (learningRate()): the first updates average quickly, later ones settle.
 * A success or a collision ends the episode in a terminal state (value 0); a timeout does not (the
 * state it stopped in still has its value) unless timeout_terminal is set (an option: then a timeout
 * is worth 0 too, so that an aliased loop that runs out of time is not credited with the value of
 * the states it loops through). With reverse_actions false (an option) the three actions that drive
 * backwards (Bw/Bw, Bw/St, St/Bw) are masked out of the table (QTable::setAllowed): the 7 front
 * sonars see nothing behind the robot.
 */
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/learning/boltzmann.h"
#include "yamabico_rl/learning/perception.h"
#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

namespace yamabico_rl {
namespace learning {

/** @brief The learning rule and the decision structure. */
struct LearnConfig {
  double alpha = 0.2;                 //!< learning rate (the largest one with alpha_min > 0)
  double alpha_min = 0.0;             //!< > 0: per-(s,a) rate max(alpha_min, min(alpha, 1/(n+1))); 0: constant alpha
  double gamma = 0.9;                 //!< discount (per decision, or per control period)
  bool discount_per_period = false;   //!< discount gamma^k for a decision lasting k periods (false: gamma per decision)
  bool repeat_until_change = true;    //!< hold an action until the state changes
  int max_repeat = 20;                //!< most control periods one decision lasts
  double collision_reward = 0.0;      //!< reward of a collision (the paper: 0)
  double step_reward = 0.0;           //!< reward per control period (< 0: a cost of time; the paper: 0)
  double initial_q = 0.0;             //!< initial value of every Q(s,a) (the paper: e.g. all zeros; > 0 is optimistic)
  std::string repeat_scope = "vision_zone"; //!< what ends a repeated action: "state" or "vision_zone" (file comment)
  int replay_episodes = 0;            //!< after each episode, re-apply the last K episodes' updates (QLearner); 0: the paper
  double lambda = 0.95;               //!< 0: one-step Q-learning online (the paper); > 0: episodic lambda-returns (QLearner)
  bool timeout_terminal = true;       //!< a timeout ends the episode in a state of value 0 (the paper: not said)
  bool reverse_actions = false;       //!< false: Bw/Bw, Bw/St and St/Bw are never chosen (the paper: all 9 actions)
  BoltzmannConfig boltzmann;

  template <class V>
  void visit(V& v) {
    v("alpha", alpha, 0.0, 1.0, "learning rate");
    v("alpha_min", alpha_min, 0.0, 1.0, "> 0: per-(s,a) rate max(alpha_min, min(alpha, 1/(n+1))) after n updates; 0: constant alpha");
    v("gamma", gamma, 0.0, 1.0, "discount factor");
    v("discount_per_period", discount_per_period, 0, 1, "discount gamma^k for a k-period decision");
    v("repeat_until_change", repeat_until_change, 0, 1, "hold an action until the state changes");
    v("max_repeat", max_repeat, 1, 100000, "most control periods per decision");
    v("collision_reward", collision_reward, -100.0, 100.0, "reward of a collision (paper: 0)");
    v("step_reward", step_reward, -10.0, 10.0, "reward per control period (paper: 0)");
    v("initial_q", initial_q, -100.0, 100.0, "initial Q value (optimistic when > 0)");
    v("repeat_scope", repeat_scope, 0, 0, "state (any state change ends a repeated action) or vision_zone (far-zone node changes do not)");
    v("replay_episodes", replay_episodes, 0, 100000, "after each episode replay the last K episodes backwards (paper: 0)");
    v("lambda", lambda, 0.0, 1.0, "0: one-step Q-learning, online (the paper); > 0: at each episode end, every decision moves towards its lambda-return (Sarsa(lambda), offline)");
    v("timeout_terminal", timeout_terminal, 0, 1, "a timeout ends the episode in a state of value 0 (false: bootstrap from it)");
    v("reverse_actions", reverse_actions, 0, 1, "false: the three actions that drive backwards (Bw/Bw, Bw/St, St/Bw) are never chosen");
    boltzmann.visit(v);
  }
  /** @brief The actions a policy may choose (QTable::setAllowed): all 9, or without the reversing three. */
  unsigned actionMask() const;
  /** @brief Whether a decision that ended with `outcome` ends in a terminal state (value 0). */
  bool terminalOutcome(sim::Outcome outcome) const;
  /** @brief Refuses unknown names (repeat_scope, boltzmann/schedule) with yamabico_rl::ParamError. */
  void check() const;
};

/** @brief One decision, as the learner sees it. */
struct Transition {
  int state = 0;
  int action = 0;
  double reward = 0.0;
  int next_state = 0;
  bool terminal = false;
  int periods = 1;  //!< control periods the decision lasted
};

/** @brief Picks actions. */
class Controller {
 public:
  virtual ~Controller() = default;
  /** @brief Start of an episode. */
  virtual void reset() {}
  /** @brief The action (0..8) in the observed state. */
  virtual int act(const Observation& obs, std::mt19937_64& rng) = 0;
  /** @brief The exploration in force at the last act() (a Boltzmann temperature, an epsilon; 0: greedy). */
  virtual double exploration() const { return 0.0; }
  /**
   * @brief The action values the last act() chose from (values[kNumActions]), when they depend on more than
   * the observation's state (a network with its history); false: ask the policy (Policy::actionValues).
   */
  virtual bool lastValues(double* values) const { (void)values; return false; }
};

struct EpisodeResult {
  sim::Outcome outcome = sim::Outcome::None;
  int steps = 0;             //!< control periods
  int decisions = 0;
  double path_length = 0.0;  //!< [m] travelled by the robot centre
  double shortest = 0.0;     //!< [m] start-to-target distance less the target radius and half the robot length
  bool touched_wall = false;      //!< the collision that ended it was with a wall
  bool touched_obstacle = false;  //!< ... with the obstacle
};

/**
 * @brief Whether a decision taken in `decision_state` goes on after `periods` control periods that
 * ended in `state` (the episode not over): repeat_until_change, periods < max_repeat and no change
 * in the sense of repeat_scope. The trainer, the evaluator and the policy node share it.
 */
bool decisionHolds(const LearnConfig& c, const StateSpace& space, int decision_state, int state, int periods);

/** @brief Learning rate of the update of an (s, a) that was updated `updates` times before. */
double learningRate(const LearnConfig& c, std::uint64_t updates);

/** @brief Discount of a decision of `periods` control periods. */
double decisionDiscount(const LearnConfig& c, int periods);
/** @brief Reward of a decision of `periods` control periods that ended with `outcome`. */
double decisionReward(const LearnConfig& c, sim::Outcome outcome, int periods);

/**
 * @brief Runs one episode from `scenario` to its end: the simulator and the perception pulled period by
 * period through a DecisionLoop (decision_loop.h). `on_transition`, when given, receives every decision's
 * transition as it completes, before the next decision is taken (an online learner updates there).
 */
EpisodeResult runEpisode(sim::World& world, Perception& perception, const sim::Scenario& scenario,
                         Controller& controller, std::mt19937_64& rng, const LearnConfig& learn,
                         const std::function<void(const Transition&)>& on_transition = {});


}  // namespace learning
}  // namespace yamabico_rl
