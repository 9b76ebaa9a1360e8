#pragma once
/**
 * @file decision_loop.h
 * @brief The decision structure of the task, written once: which control period starts a decision, how
 * long an action is held, and the transition each decision leaves for the learner.
 *
 * It is fed one observation per control period and answers with the command for the next period. The
 * in-process loop (runEpisode: the trainer, evaluate, the tools) pulls observations from the simulator and
 * feeds them; the q_policy node's agent (OnlineAgent) feeds the states the graph pushes, as they pair up.
 * Both therefore decide, hold and learn identically (test/unit/test_online_agent.cpp, the lockstep
 * equivalence rostests).
 *
 * A decision picks an action in the observed state (Controller::act). With `repeat_until_change` the action
 * is held, period after period, while decisionHolds() (the state unchanged in the sense of repeat_scope, at
 * most max_repeat periods). When a decision ends, in the observation that ends it or at the episode's end,
 * its transition (state, action, reward, next state, terminal, periods: episode.h) goes to the sink given to
 * begin() before the next decision is taken, so that an online learner has updated when the next action is
 * chosen.
 */
#include <functional>
#include <random>
#include <vector>

#include "yamabico_rl/learning/episode.h"

namespace yamabico_rl {
namespace learning {

class DecisionLoop {
 public:
  /** @brief The decision in progress. */
  struct Decision {
    bool active = false;
    int state = 0;    //!< the combined state it was taken in
    int action = 0;
    int periods = 0;  //!< control periods it has lasted
  };

  /** @brief What step() did with one observation. */
  struct Step {
    int action = -1;         //!< the command for the next control period
    bool decided = false;    //!< a new decision (false: the one in progress holds)
    int periods = 0;         //!< held: the periods the decision has lasted so far; decided: 0
    bool completed = false;  //!< a decision ended here (its transition went to the sink, last())
  };

  /** @brief A point to come back to (rewind()): the decision in progress and the episode's transitions. */
  struct Mark {
    Decision decision;
    size_t transitions = 0;
  };

  using Sink = std::function<void(const Transition&)>;

  DecisionLoop(const LearnConfig& learn, const StateSpace& space) : c_(learn), space_(space) {}

  /**
   * @brief Starts an episode: @p controller decides in it with @p rng (neither owned; both must outlive the
   * episode); @p sink, when given, receives every completed transition. The controller is not reset here.
   */
  void begin(Controller& controller, std::mt19937_64& rng, Sink sink = {});
  /** @brief The observation of a control period of an episode that goes on (see the file comment). */
  Step step(const Observation& obs);
  /**
   * @brief The episode ended with @p outcome, observed in @p obs: the decision in progress ends with the
   * outcome's reward (terminal or not as LearnConfig::terminalOutcome says). False when none was in progress.
   */
  bool end(const Observation& obs, sim::Outcome outcome);
  /** @brief Takes @p action, already being executed, as the decision taken in @p obs (no controller call). */
  void adopt(const Observation& obs, int action);
  /** @brief Forgets the decision in progress without a transition (an abandoned episode). */
  void abandon() { decision_.active = false; }

  const Decision& decision() const { return decision_; }
  /** @brief The transition of the decision that ended last. */
  const Transition& last() const { return transitions_.back(); }
  /** @brief The transitions of this episode so far, in order. */
  const std::vector<Transition>& transitions() const { return transitions_; }
  const LearnConfig& config() const { return c_; }
  /** @brief Decisions taken (controller calls) since construction. */
  long long decisions() const { return decisions_; }

  Mark mark() const { return Mark{decision_, transitions_.size()}; }
  /** @brief Back to @p m: the decision in progress as it was, the transitions completed since dropped. */
  void rewind(const Mark& m);

 private:
  void complete(int next_state, sim::Outcome outcome);
  int decide(const Observation& obs);

  LearnConfig c_;
  StateSpace space_;
  Controller* controller_ = nullptr;
  std::mt19937_64* rng_ = nullptr;
  Sink sink_;
  Decision decision_;
  std::vector<Transition> transitions_;
  long long decisions_ = 0;
};

}  // namespace learning
}  // namespace yamabico_rl
