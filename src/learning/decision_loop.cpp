#include "yamabico_rl/learning/decision_loop.h"

namespace yamabico_rl {
namespace learning {

void DecisionLoop::begin(Controller& controller, std::mt19937_64& rng, Sink sink) {
  controller_ = &controller;
  rng_ = &rng;
  sink_ = std::move(sink);
  decision_ = Decision();
  transitions_.clear();
}

int DecisionLoop::decide(const Observation& obs) {
  const int a = controller_->act(obs, *rng_);
  decision_ = Decision{true, obs.state, a, 0};
  ++decisions_;
  return a;
}

void DecisionLoop::complete(int next_state, sim::Outcome outcome) {
  Transition tr;
  tr.state = decision_.state;
  tr.action = decision_.action;
  tr.reward = decisionReward(c_, outcome, decision_.periods);
  tr.next_state = next_state;
  tr.terminal = c_.terminalOutcome(outcome);
  tr.periods = decision_.periods;
  transitions_.push_back(tr);
  if (sink_) sink_(transitions_.back());
}

DecisionLoop::Step DecisionLoop::step(const Observation& obs) {
  Step st;
  if (decision_.active) {
    ++decision_.periods;
    if (decisionHolds(c_, space_, decision_.state, obs.state, decision_.periods)) {
      st.action = decision_.action;
      st.periods = decision_.periods;
      return st;
    }
    complete(obs.state, sim::Outcome::None);
    st.completed = true;
  }
  st.action = decide(obs);
  st.decided = true;
  return st;
}

bool DecisionLoop::end(const Observation& obs, sim::Outcome outcome) {
  const bool was_active = decision_.active;
  decision_.active = false;
  if (!was_active || outcome == sim::Outcome::None || outcome == sim::Outcome::Reset) return false;
  ++decision_.periods;
  complete(obs.state, outcome);
  return true;
}

void DecisionLoop::adopt(const Observation& obs, int action) { decision_ = Decision{true, obs.state, action, 0}; }

void DecisionLoop::rewind(const Mark& m) {
  decision_ = m.decision;
  if (transitions_.size() > m.transitions) transitions_.resize(m.transitions);
}

}  // namespace learning
}  // namespace yamabico_rl
