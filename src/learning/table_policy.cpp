#include "yamabico_rl/learning/table_policy.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace learning {
namespace {

/** q_table.txt's header, up to and including "values". */
struct TableHeader {
  int version = 0, vision = 0, sonar_states = 0, actions = 0;
  std::string map_name;
  std::string config_hash;  //!< version 2: the hash of the config saved with it
};

/** Reads the header from @p in; throws PolicyError("<qpath>: what is wrong"). */
TableHeader readTableHeader(std::istream& in, const std::string& qpath) {
  auto fail = [&](const std::string& what) -> PolicyError { return PolicyError(qpath + ": " + what); };
  TableHeader h;
  std::string magic, key;
  if (!(in >> magic >> h.version) || magic != "yamabico_q_table") throw fail("not a yamabico Q table");
  if (h.version != 1 && h.version != kPolicyVersion) {
    throw fail("version " + std::to_string(h.version) + " (this build reads 1 and " + std::to_string(kPolicyVersion) + ")");
  }
  if (!(in >> key >> h.vision) || key != "vision_states") throw fail("expected 'vision_states N'");
  if (!(in >> key >> h.sonar_states) || key != "sonar_states") throw fail("expected 'sonar_states N'");
  if (!(in >> key >> h.actions) || key != "actions") throw fail("expected 'actions N'");
  if (!(in >> key >> h.map_name) || key != "map") throw fail("expected 'map FILE'");
  if (h.version >= 2 && (!(in >> key >> h.config_hash) || key != "config")) throw fail("expected 'config HASH'");
  if (!(in >> key) || key != "values") throw fail("expected 'values'");
  return h;
}

/** The config the committed table of @p dir was saved with; false when there is no readable table. */
bool committedTableConfig(const std::string& dir, std::string& out) {
  std::string text, why;
  if (!readWholeFile(dir + "/" + kTableFile, text)) return false;
  std::istringstream in(text);
  TableHeader h;
  try {
    h = readTableHeader(in, dir + "/" + kTableFile);
  } catch (const PolicyError&) {
    return false;  // no readable table: nothing to keep
  }
  return findRecordedConfig(dir, kTableFile, h.version, h.config_hash, out, why);
}

}  // namespace

// --- QController ----------------------------------------------------------------------------------------

double QController::stateTemperature(int s) const {
  if (temperature_ <= 0.0) return 0.0;
  if (visits_ && boltzmann_.perState()) return scheduledTemperature(boltzmann_, (*visits_)[static_cast<size_t>(s)]);
  return temperature_;
}

int QController::act(const Observation& obs, std::mt19937_64& rng) {
  const double ts = stateTemperature(obs.state);
  last_temperature_ = ts;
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


// --- QLearner -------------------------------------------------------------------------------------------

QLearner::QLearner(QTable& q, const LearnConfig& c)
    : q_(q), c_(c), visits_(static_cast<size_t>(q.states()), 0),
      updates_(static_cast<size_t>(q.states()) * static_cast<size_t>(q.actions()), 0) {}

void QLearner::apply(const Transition& tr, double alpha) {
  q_.update(tr.state, tr.action, tr.reward, tr.next_state, tr.terminal, alpha, decisionDiscount(c_, tr.periods));
}

void QLearner::update(const Transition& tr) {
  std::uint32_t& n = updates_[static_cast<size_t>(tr.state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(tr.action)];
  last_ = Last{true, tr.state, tr.action, q_.q(tr.state, tr.action), false, false};
  if (c_.lambda <= 0.0) apply(tr, learningRate(c_, n));
  if (n < UINT32_MAX) {
    ++n;
    last_.counted_update = true;
  }
  std::uint32_t& v = visits_[static_cast<size_t>(tr.state)];
  if (v < UINT32_MAX) {
    ++v;
    last_.counted_visit = true;
  }
}

void QLearner::retractLast() {
  if (!last_.valid) throw std::logic_error("QLearner::retractLast: no update to take back");
  q_.set(last_.state, last_.action, last_.value);
  if (last_.counted_update) --updates_[static_cast<size_t>(last_.state) * static_cast<size_t>(q_.actions()) + static_cast<size_t>(last_.action)];
  if (last_.counted_visit) --visits_[static_cast<size_t>(last_.state)];
  last_.valid = false;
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
  last_.valid = false;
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


// --- TablePolicy ----------------------------------------------------------------------------------------

TablePolicy::TablePolicy(QTable q, sonar::KohonenMap map, const LearnConfig& learn)
    : q_(std::move(q)), map_(std::move(map)) {
  configure(learn);
}

void TablePolicy::configure(const LearnConfig& learn) {
  learn.check();
  learn_ = learn;
  q_.setAllowed(learn_.actionMask());
  learner_ = std::make_unique<QLearner>(q_, learn_);
}

void TablePolicy::checkFits(const StateSpace& space) const {
  if (q_.states() != space.size() || q_.actions() != kNumActions) {
    throw std::invalid_argument("the Q table (" + std::to_string(q_.states()) + " x " + std::to_string(q_.actions()) +
                                ") does not fit the state space (" + std::to_string(space.size()) + " x " +
                                std::to_string(kNumActions) + ")");
  }
}

std::unique_ptr<Controller> TablePolicy::controller(const ActingMode& mode) const {
  const double t = mode.explore ? scheduledTemperature(learn_.boltzmann, mode.episode) : mode.temperature;
  auto c = std::make_unique<QController>(q_, learn_.boltzmann, t);
  if (mode.explore) c->setVisits(&learner_->visits());
  return c;
}

void TablePolicy::actionValues(const Observation& obs, double* values) const {
  for (int a = 0; a < kNumActions; ++a) {
    values[a] = obs.state >= 0 && obs.state < q_.states() && a < q_.actions() ? q_.q(obs.state, a) : std::nan("");
  }
}

void TablePolicy::save(const std::string& dir, const std::string& config_yaml, const std::string& summary_json) const {
  const int sonar_states = map_.nodeCount() + sonar::kNearCodes;
  saveTable(dir, q_, map_, q_.states() / sonar_states, config_yaml, summary_json);
}

std::string TablePolicy::describe() const {
  const int sonar_states = map_.nodeCount() + sonar::kNearCodes;
  nlohmann::json allowed = nlohmann::json::array();
  for (int a = 0; a < q_.actions(); ++a) {
    if (q_.allowed(a)) allowed.push_back(a);
  }
  return nlohmann::json{{"kind", kind()},
                        {"vision_states", q_.states() / sonar_states},
                        {"sonar_states", sonar_states},
                        {"states", q_.states()},
                        {"actions", q_.actions()},
                        {"allowed_actions", allowed},
                        {"map", {{"cols", map_.cols()}, {"rows", map_.rows()}, {"nodes", map_.nodeCount()}}},
                        {"touched", q_.touched()}}
      .dump();
}

// --- q_table.txt ----------------------------------------------------------------------------------------

void saveTable(const std::string& dir, const QTable& q, const sonar::KohonenMap& map, int vision_states,
               const std::string& config_yaml, const std::string& summary_json) {
  const int sonar_states = map.nodeCount() + sonar::kNearCodes;
  if (q.states() != vision_states * sonar_states) throw PolicyError("the Q table does not fit the map's state space");
  const std::string map_text = sonar::somMapToString(map);
  const std::string map_name = mapFileName(map_text);
  std::string text;
  text.reserve(static_cast<size_t>(q.states()) * 9 * 12 + 256);
  text += "yamabico_q_table " + std::to_string(kPolicyVersion) + "\n";
  text += "vision_states " + std::to_string(vision_states) + "\n";
  text += "sonar_states " + std::to_string(sonar_states) + "\n";
  text += "actions " + std::to_string(q.actions()) + "\n";
  text += "map " + map_name + "\n";
  text += "config " + (config_yaml.empty() ? std::string("none") : contentHash(config_yaml)) + "\n";
  text += "values\n";
  char buf[32];
  for (int s = 0; s < q.states(); ++s) {
    for (int a = 0; a < q.actions(); ++a) {
      std::snprintf(buf, sizeof(buf), a ? " %.17g" : "%.17g", q.q(s, a));
      text += buf;
    }
    text += "\n";
  }
  text += "end\n";
  writePolicyDirectory(dir, kTableFile, text, {{map_name, map_text}}, config_yaml, summary_json, committedTableConfig);
}

TableFiles loadTable(const std::string& dir, const PolicyExpectation& expect) {
  const std::string qpath = dir + "/" + kTableFile;
  std::string text;
  if (!readWholeFile(qpath, text)) {
    throw PolicyError("no policy at '" + dir + "' (cannot read " + qpath + "); train one with ./yamabico train --out " + dir);
  }
  std::istringstream in(text);
  auto fail = [&](const std::string& what) -> PolicyError { return PolicyError(qpath + ": " + what); };
  const TableHeader h = readTableHeader(in, qpath);
  const int vision = h.vision, sonar_states = h.sonar_states, actions = h.actions;
  std::string key;
  if (vision < 1 || sonar_states < 129 || actions != kNumActions || vision > 1000 || sonar_states > 1000000) {
    throw fail("implausible dimensions " + std::to_string(vision) + " x " + std::to_string(sonar_states) + " x " + std::to_string(actions));
  }
  if (expect.vision_states > 0 && vision != expect.vision_states) {
    throw fail("learned with " + std::to_string(vision) + " vision states, this system has " + std::to_string(expect.vision_states));
  }
  if (expect.sonar_states > 0 && sonar_states != expect.sonar_states) {
    throw fail("learned with " + std::to_string(sonar_states) + " sonar states, this system has " + std::to_string(expect.sonar_states));
  }
  // Every value takes at least two bytes (a digit and a separator): a header that declares more than the
  // file can hold is refused before its table is allocated.
  const long long declared = static_cast<long long>(vision) * sonar_states * actions;
  if (declared * 2 > static_cast<long long>(text.size())) {
    throw fail("truncated: the header declares " + std::to_string(declared) + " values, the file has " +
               std::to_string(text.size()) + " bytes");
  }
  TableFiles p;
  p.q = QTable(vision * sonar_states, actions);
  for (int s = 0; s < p.q.states(); ++s) {
    for (int a = 0; a < actions; ++a) {
      std::string token;
      if (!(in >> token)) throw fail("truncated at value (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        throw fail("malformed value '" + token + "' at (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      }
      if (!std::isfinite(v)) throw fail("non-finite value at (" + std::to_string(s) + ", " + std::to_string(a) + ")");
      p.q.set(s, a, v);
    }
  }
  if (!(in >> key) || key != "end") throw fail("truncated: no 'end' after the values (or too many values)");
  if (h.map_name.find('/') != std::string::npos) throw fail("map name must be a file in the policy directory");
  p.map = readPolicyMap(dir, h.map_name);
  if (p.map.nodeCount() + sonar::kNearCodes != sonar_states) {
    throw PolicyError(dir + "/" + h.map_name + ": a " + std::to_string(p.map.nodeCount()) +
                      "-node map does not give the table's " + std::to_string(sonar_states) + " sonar states");
  }
  std::string why;
  if (!findRecordedConfig(dir, kTableFile, h.version, h.config_hash, p.config_yaml, why)) throw PolicyError(why);
  LoadedPolicy summary;
  readPolicySummary(dir, text, summary);
  p.summary_json = summary.summary_json;
  p.summary_stale = summary.summary_stale;
  return p;
}

PolicyKind tablePolicyKind() {
  PolicyKind k;
  k.name = kTableKind;
  k.commit_file = kTableFile;
  k.load = [](const std::string& dir, const PolicyExpectation& expect) {
    TableFiles f = loadTable(dir, expect);
    LoadedPolicy p;
    p.policy = std::make_unique<TablePolicy>(std::move(f.q), std::move(f.map));
    p.config_yaml = std::move(f.config_yaml);
    p.summary_json = std::move(f.summary_json);
    p.summary_stale = f.summary_stale;
    return p;
  };
  return k;
}

}  // namespace learning
}  // namespace yamabico_rl
