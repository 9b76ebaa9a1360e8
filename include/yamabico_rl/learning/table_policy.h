#pragma once
/**
 * @file table_policy.h
 * @brief The paper's policy: a Q table over the 2,464 combined states (learning::Policy of kind "table"),
 * Boltzmann or greedy selection over it (QController), its learner (QLearner: one-step Q-learning, and the
 * package's options), and its commit file q_table.txt.
 *
 * q_table.txt, version 2 (text, whitespace-separated):
 * @code
 *   yamabico_q_table 2
 *   vision_states 11
 *   sonar_states 224
 *   actions 9
 *   map som_0123456789abcdef.map
 *   config 0123456789abcdef      (contentHash of the config.yaml saved with it, or none)
 *   values
 *   <vision_states * sonar_states lines of 9 numbers, row s = v * sonar_states + sonar, %.17g>
 *   end
 * @endcode
 * saveTable() writes it with writePolicyDirectory() (policy.h): a save killed at any moment leaves the
 * previous table loadable with its own map and config, or the new one. A config.yaml that is neither the
 * table's nor its predecessor's is refused (it was edited or replaced: it decides the actions and the
 * simulator the table is read with). Version 1 tables (no config hash) still load. Loading checks the header,
 * the dimensions against the map, the map's and the config's hash, and that every value is finite; anything
 * else is refused with a message naming the file and what is wrong. The same seed writes the same bytes.
 */
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/q_table.h"
#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace learning {

constexpr int kPolicyVersion = 2;
constexpr const char* kTableKind = "table";
constexpr const char* kTableFile = "q_table.txt";

/**
 * @brief Boltzmann sampling (temperature > 0) or greedy (temperature 0) over a Q table.
 *
 * With the "visits" schedule and per-state decision counts given (setVisits), a sampling controller
 * uses each state's own temperature scheduledTemperature(boltzmann, visits[s]) instead of the fixed
 * one (which then only switches sampling on, > 0, or off, 0).
 */
class QController : public Controller {
 public:
  QController(const QTable& q, const BoltzmannConfig& boltzmann, double temperature)
      : q_(q), boltzmann_(boltzmann), temperature_(temperature) {}
  void setTemperature(double t) { temperature_ = t; }
  double temperature() const { return temperature_; }
  /** @brief Per-state decision counts for the "visits" schedule (not owned; nullptr: none). */
  void setVisits(const std::vector<std::uint32_t>* visits) { visits_ = visits; }
  /** @brief The temperature sampling uses in state s before spread scaling (0: greedy). */
  double stateTemperature(int s) const;
  int act(const Observation& obs, std::mt19937_64& rng) override;
  /** @brief The temperature of the state of the last act() (stateTemperature), 0 before. */
  double exploration() const override { return last_temperature_; }

 private:
  const QTable& q_;
  BoltzmannConfig boltzmann_;
  double temperature_;
  const std::vector<std::uint32_t>* visits_ = nullptr;
  double last_temperature_ = 0.0;
};

/**
 * @brief The learner's side of one-step Q-learning: each decision's update with the learning-rate schedule,
 * the per-state decision counts (the "visits" temperature schedule reads them) and the per-(s, a) update
 * counts (the sample-average rate reads them), and, with replay_episodes = K > 0, experience replay (Lin
 * 1992): after each episode the transitions of the last K episodes (this one included) are applied again,
 * newest episode first and each from its last decision to its first, so that a reward reaches the start of
 * the path at once and every lived transition is used K times. Replayed updates are the same one-step rule
 * (at the rate of the pair's last update) and are not counted. Deterministic: no random choice is involved.
 *
 * With lambda > 0 (an option, not the paper) update() applies nothing to the table (it still counts),
 * and endEpisode() moves each decision's Q(s_t, a_t) towards its lambda-return, computed backwards
 * over the episode with the table as it was before the episode:
 *   G_t = r_t + g_t ((1 - lambda) Q(s_t+1, a_t+1) + lambda G_t+1),   G of the last decision =
 *   r (terminal) or r + g max_a Q(s', a) (timeout),
 * i.e. offline Sarsa(lambda) (Loch and Singh 1998: eligibility traces find good memoryless policies
 * where one-step Q-learning is misled by states that look alike). lambda = 1 is Monte Carlo.
 */
class QLearner {
 public:
  QLearner(QTable& q, const LearnConfig& c);
  /** @brief One decision's update, at once (online). */
  void update(const Transition& tr);
  /** @brief Takes back the last update() (its value and its counts); once, before endEpisode(). */
  void retractLast();
  /** @brief End of an episode whose transitions (in order) are `episode`: the returns and replay, if any. */
  void endEpisode(const std::vector<Transition>& episode);
  /** @brief Decisions taken per state (QController::setVisits). */
  const std::vector<std::uint32_t>& visits() const { return visits_; }
  /** @brief Updates applied per (s, a), index s * actions + a. */
  const std::vector<std::uint32_t>& updates() const { return updates_; }
  const QTable& table() const { return q_; }

 private:
  void apply(const Transition& tr, double alpha);
  void lambdaReturns(const std::vector<Transition>& episode);
  /** What the last update() changed. */
  struct Last {
    bool valid = false;
    int state = 0, action = 0;
    double value = 0.0;  //!< Q(s, a) before
    bool counted_update = false, counted_visit = false;
  };
  QTable& q_;
  LearnConfig c_;
  std::vector<std::uint32_t> visits_;
  std::vector<std::uint32_t> updates_;
  std::deque<std::vector<Transition>> memory_;  //!< the last replay_episodes episodes, newest last
  Last last_;
};

/**
 * @brief The lambda-return of every decision of an episode (QLearner's formula above), from the
 * table as it is; c.lambda, gamma and discount_per_period are read.
 */
std::vector<double> lambdaTargets(const QTable& q, const LearnConfig& c, const std::vector<Transition>& episode);
/**
 * @brief Offline Sarsa(lambda) at a constant rate c.alpha: each decision's Q(s, a) moves towards its
 * lambda-return, from the last decision to the first.
 */
void applyLambdaReturns(QTable& q, const LearnConfig& c, const std::vector<Transition>& episode);

/** @brief The table and the map, as a policy (see the file comment). Not copyable: the learner refers to the table. */
class TablePolicy : public Policy {
 public:
  /** @param q the table (states = 11 x the map's sonar states); @param map the perception's Kohonen map */
  TablePolicy(QTable q, sonar::KohonenMap map, const LearnConfig& learn = LearnConfig());
  TablePolicy(const TablePolicy&) = delete;
  TablePolicy& operator=(const TablePolicy&) = delete;

  std::string kind() const override { return kTableKind; }
  void configure(const LearnConfig& learn) override;
  void checkFits(const StateSpace& space) const override;
  std::unique_ptr<Controller> controller(const ActingMode& mode) const override;
  void learn(const Transition& tr) override { learner_->update(tr); }
  void endEpisode(const std::vector<Transition>& episode) override { learner_->endEpisode(episode); }
  void retractLast() override { learner_->retractLast(); }
  void actionValues(const Observation& obs, double* values) const override;
  unsigned actionMask() const override { return q_.allowedMask(); }
  const sonar::KohonenMap& map() const override { return map_; }
  void save(const std::string& dir, const std::string& config_yaml, const std::string& summary_json) const override;
  std::string describe() const override;

  const QTable& table() const { return q_; }
  const QLearner& learner() const { return *learner_; }
  const LearnConfig& learning() const { return learn_; }

 private:
  QTable q_;
  sonar::KohonenMap map_;
  LearnConfig learn_;
  std::unique_ptr<QLearner> learner_;
};

/** @brief The files of a table policy as read (loadTable()). */
struct TableFiles {
  QTable q{1, 1};
  sonar::KohonenMap map{1, 1, sonar::Topology::kRectangular, 7, 1.0};
  std::string config_yaml;   //!< the text of config.yaml ("" when absent)
  std::string summary_json;  //!< the text of summary.json ("" when absent or stale)
  /** @brief summary.json names another table (a save killed between its summary and its table). */
  bool summary_stale = false;
};

/** @brief Writes a table policy directory (created when missing); see the file comment. */
void saveTable(const std::string& dir, const QTable& q, const sonar::KohonenMap& map, int vision_states,
               const std::string& config_yaml, const std::string& summary_json);

/** @brief Loads and checks a table policy directory; throws PolicyError. */
TableFiles loadTable(const std::string& dir, const PolicyExpectation& expect = {});

/** @brief The table kind for registerPolicyKind() (always registered). */
PolicyKind tablePolicyKind();

}  // namespace learning
}  // namespace yamabico_rl
