#include "yamabico_rl/learning/deep/deep_policy.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "yamabico_rl/learning/deep/deep_trainer.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

namespace {

/** The commit file as read. */
struct DeepHeader {
  int version = 0;
  std::string map_name, model_name, config_hash;
};

DeepHeader readHeader(const std::string& text, const std::string& path) {
  auto fail = [&](const std::string& what) -> PolicyError { return PolicyError(path + ": " + what); };
  std::istringstream in(text);
  DeepHeader h;
  std::string magic;
  if (!(in >> magic >> h.version) || magic != "yamabico_deep_policy") {
    throw fail("not a deep policy commit file (expected 'yamabico_deep_policy " + std::to_string(kDeepPolicyVersion) + "')");
  }
  if (h.version != kDeepPolicyVersion) {
    throw fail("version " + std::to_string(h.version) + "; this program reads version " + std::to_string(kDeepPolicyVersion));
  }
  std::string key;
  for (const char* want : {"map", "model", "config"}) {
    std::string value;
    if (!(in >> key >> value) || key != want) throw fail(std::string("expected a '") + want + " ...' line");
    if (key == "map") h.map_name = value;
    if (key == "model") h.model_name = value;
    if (key == "config") h.config_hash = value;
  }
  for (const std::string* name : {&h.map_name, &h.model_name}) {
    if (name->empty() || name->find('/') != std::string::npos) throw fail("'" + *name + "' is not a file of the policy directory");
  }
  return h;
}

std::string commitText(const std::string& map_name, const std::string& model_name, const std::string& config_yaml) {
  return "yamabico_deep_policy " + std::to_string(kDeepPolicyVersion) + "\nmap " + map_name + "\nmodel " + model_name +
         "\nconfig " + contentHash(config_yaml) + "\n";
}

bool committedDeepConfig(const std::string& dir, std::string& config) {
  std::string text;
  if (!readWholeFile(dir + "/" + kDeepFile, text)) return false;
  try {
    const DeepHeader h = readHeader(text, dir);
    std::string why;
    return findRecordedConfig(dir, kDeepFile, 2, h.config_hash, config, why);
  } catch (const PolicyError&) {
    return false;
  }
}

}  // namespace

std::string modelFileName(const std::string& model_bytes) { return "model_" + contentHash(model_bytes) + ".ydqn"; }

LearnConfig deepDecisionConfig(const DqnConfig& dqn) {
  LearnConfig c;
  c.repeat_until_change = false;  // the network decides every control period
  c.max_repeat = 1;
  c.gamma = dqn.gamma;
  c.discount_per_period = true;
  c.lambda = 0.0;
  c.reverse_actions = dqn.reverse_actions;
  c.timeout_terminal = dqn.timeout_terminal;
  return c;
}

DeepModel makeModel(const DeepTrainResult& r, const DeepSetup& setup) {
  DeepModel m;
  m.layout = r.layout;
  m.net = r.net;
  m.config_yaml = deepSetupToYaml(setup);
  return m;
}

// --- DeepController ------------------------------------------------------------------------------------------

DeepController::DeepController(const DeepModel& model, const DeepSetup& setup, double temperature)
    : encoder_(setup.deep.observation, setup.sim.sonar.max_range, decisionLimit(setup.sim, setup.deep.dqn)),
      q_(model.net), mask_(setup.deep.dqn.actionMask()), temperature_(temperature) {
  if (setup.deep.observation.image) {
    throw ModelError("this deep model looks at the camera image, which the decision loop's observations do not carry");
  }
  if (setup.deep.dqn.action_repeat != 1) {
    throw ModelError("this deep model decides every " + std::to_string(setup.deep.dqn.action_repeat) +
                     " control periods; the decision loop runs it every period");
  }
  checkLayout(model.layout, encoder_.layout(), "deep controller");
  x_.assign(static_cast<size_t>(encoder_.size()), 0.0f);
  for (float& v : values_) v = std::numeric_limits<float>::quiet_NaN();
}

bool DeepController::lastValues(double* values) const {
  for (int a = 0; a < kNumActions; ++a) values[a] = values_[a];
  return true;
}

void DeepController::reset() {
  encoder_.reset();
  last_action_ = -1;
}

int DeepController::act(const Observation& obs, std::mt19937_64& rng) {
  SensorFrame f;
  f.detection = obs.detection;
  f.vision_state = obs.vision;
  f.front_ranges = obs.front_ranges.data();
  encoder_.observe(f, last_action_, x_.data());
  q_.values(x_.data(), values_);
  if (temperature_ <= 0.0) {
    last_action_ = maskedArgmax(values_, kNumActions, mask_);
    return last_action_;
  }
  // Boltzmann over the allowed actions' values
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < kNumActions; ++a) {
    if ((mask_ >> a) & 1u) best = std::max(best, static_cast<double>(values_[a]));
  }
  double w[kNumActions], sum = 0.0;
  for (int a = 0; a < kNumActions; ++a) {
    w[a] = ((mask_ >> a) & 1u) ? std::exp((values_[a] - best) / temperature_) : 0.0;
    sum += w[a];
  }
  double u = std::uniform_real_distribution<double>(0.0, sum)(rng);
  last_action_ = maskedArgmax(values_, kNumActions, mask_);
  for (int a = 0; a < kNumActions; ++a) {
    if (w[a] <= 0.0) continue;
    if (u < w[a]) {
      last_action_ = a;
      break;
    }
    u -= w[a];
  }
  return last_action_;
}

// --- DeepPolicy ----------------------------------------------------------------------------------------------

DeepPolicy::DeepPolicy(DeepModel model, sonar::KohonenMap map) : model_(std::move(model)), map_(std::move(map)) {
  setup_ = deepSetupFromYaml(model_.config_yaml, "the deep model's configuration");
  const DeepPerception perception(setup_.sim, setup_.tracker, setup_.deep.observation,
                                  decisionLimit(setup_.sim, setup_.deep.dqn));
  checkLayout(model_.layout, perception.layout(), "the deep model");
}

void DeepPolicy::configure(const LearnConfig& learn) {
  learn.check();
  if (setup_.deep.observation.image || setup_.deep.dqn.action_repeat != 1) {
    // what the decision loop cannot run (the trainer can): refused before anything acts
    try {
      DeepController probe(model_, setup_);
    } catch (const ModelError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  if (learn.repeat_until_change) {
    throw std::invalid_argument("a deep policy decides every control period: learning/repeat_until_change must be "
                                "false (the policy's recorded config.yaml has it so)");
  }
}

void DeepPolicy::checkFits(const StateSpace& space) const {
  const int sonar_states = map_.nodeCount() + sonar::kNearCodes;
  if (space.size() != vision::kNumVisionStates * sonar_states) {
    throw std::invalid_argument("the deep policy's map gives " + std::to_string(sonar_states) +
                                " sonar states, the state space has " + std::to_string(space.size()) + " states");
  }
}

std::unique_ptr<Controller> DeepPolicy::controller(const ActingMode& mode) const {
  if (mode.explore) {
    throw std::invalid_argument("a deep policy does not learn online; train it with ./yamabico train --learner deep");
  }
  return std::make_unique<DeepController>(model_, setup_, mode.temperature);
}

void DeepPolicy::learn(const Transition&) {
  throw std::logic_error("a deep policy does not learn online; train it with ./yamabico train --learner deep");
}

void DeepPolicy::endEpisode(const std::vector<Transition>&) {
  throw std::logic_error("a deep policy does not learn online; train it with ./yamabico train --learner deep");
}

void DeepPolicy::actionValues(const Observation& obs, double* values) const {
  DeepController c(model_, setup_);
  std::mt19937_64 rng(0);
  c.act(obs, rng);
  for (int a = 0; a < kNumActions; ++a) values[a] = c.values()[a];
}

void DeepPolicy::save(const std::string& dir, const std::string& config_yaml, const std::string& summary_json) const {
  if (!config_yaml.empty() && config_yaml != model_.config_yaml) {
    throw PolicyError("a deep policy is saved with the configuration its model carries, not another");
  }
  const std::string bytes = encodeModel(model_);
  const std::string map_text = sonar::somMapToString(map_);
  const std::string map_name = mapFileName(map_text), model_name = modelFileName(bytes);
  writePolicyDirectory(dir, kDeepFile, commitText(map_name, model_name, model_.config_yaml),
                       {{map_name, map_text}, {model_name, bytes}}, model_.config_yaml, summary_json,
                       committedDeepConfig);
}

std::string DeepPolicy::describe() const {
  nlohmann::json allowed = nlohmann::json::array();
  for (int a = 0; a < kNumActions; ++a) {
    if ((actionMask() >> a) & 1u) allowed.push_back(a);
  }
  nlohmann::json hidden = nlohmann::json::array();
  for (const DenseLayer& l : model_.net.hidden) hidden.push_back(l.out);
  const ObservationConfig& o = setup_.deep.observation;
  return nlohmann::json{{"kind", kind()},
                        {"inputs", model_.layout.size()},
                        {"layout", model_.layout.names},
                        {"observation",
                         {{"sonar", o.sonar}, {"target", o.target}, {"actions", o.actions}, {"history", o.history},
                          {"memory", o.memory}, {"elapsed", o.elapsed}, {"image", o.image}}},
                        {"network", {{"hidden", hidden}, {"dueling", model_.net.dueling}, {"parameters", model_.net.parameterCount()}}},
                        {"actions", kNumActions},
                        {"allowed_actions", allowed},
                        {"map", {{"cols", map_.cols()}, {"rows", map_.rows()}, {"nodes", map_.nodeCount()}}}}
      .dump();
}

// --- deep_policy.txt -----------------------------------------------------------------------------------------

LoadedPolicy loadDeepPolicy(const std::string& dir, const PolicyExpectation& expect) {
  const std::string path = dir + "/" + kDeepFile;
  std::string text;
  if (!readWholeFile(path, text)) throw PolicyError("no deep policy at '" + dir + "' (cannot read " + path + ")");
  const DeepHeader h = readHeader(text, path);
  const std::string mpath = dir + "/" + h.model_name;
  std::string bytes;
  if (!readWholeFile(mpath, bytes)) throw PolicyError("cannot read the policy's model " + mpath);
  if (modelFileName(bytes) != h.model_name) throw ModelError(mpath + ": content does not match its hash (corrupt or truncated)");
  DeepModel model = decodeModel(bytes, mpath);
  sonar::KohonenMap map = readPolicyMap(dir, h.map_name);
  if (expect.sonar_states > 0 && map.nodeCount() + sonar::kNearCodes != expect.sonar_states) {
    throw PolicyError(dir + "/" + h.map_name + ": a " + std::to_string(map.nodeCount()) + "-node map gives " +
                      std::to_string(map.nodeCount() + sonar::kNearCodes) + " sonar states, this system has " +
                      std::to_string(expect.sonar_states));
  }
  LoadedPolicy p;
  std::string why;
  if (!findRecordedConfig(dir, kDeepFile, 2, h.config_hash, p.config_yaml, why)) throw PolicyError(why);
  if (p.config_yaml != model.config_yaml) {
    throw PolicyError(dir + "/" + kConfigFile + " is not the configuration " + mpath + " carries");
  }
  try {
    p.policy = std::make_unique<DeepPolicy>(std::move(model), std::move(map));
  } catch (const ParamError& e) {
    throw ModelError(mpath + ": its configuration: " + e.what());
  } catch (const ModelError& e) {
    throw ModelError(mpath + ": " + e.what());
  }
  readPolicySummary(dir, text, p);
  return p;
}

PolicyKind deepPolicyKind() {
  PolicyKind k;
  k.name = kDeepKind;
  k.commit_file = kDeepFile;
  k.load = loadDeepPolicy;
  k.payload_patterns = {{"model_", ".ydqn"}};
  return k;
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
