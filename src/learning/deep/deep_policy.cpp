#include "yamabico_rl/learning/deep/deep_policy.h"

#include <sys/stat.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/policy.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

namespace {
bool readText(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return !in.bad();
}
}  // namespace

bool isDeepPolicyDir(const std::string& dir) {
  struct stat st {};
  return stat((dir + "/" + kModelFile).c_str(), &st) == 0;
}

DeepModel makeModel(const DeepTrainResult& r, const DeepSetup& setup) {
  DeepModel m;
  m.layout = r.layout;
  m.net = r.net;
  m.config_yaml = deepSetupToYaml(setup);
  return m;
}

void saveDeepPolicy(const std::string& dir, const DeepModel& model, const std::string& summary_json,
                    const std::string& curve_csv) {
  makeDirectories(dir);
  const std::string bytes = encodeModel(model);
  writeFileAtomically(dir + "/config.yaml", model.config_yaml);
  std::ostringstream layout;
  layout << "# The network's inputs in order: name, then offset and scale (input = (value - offset) / scale).\n";
  for (int i = 0; i < model.layout.size(); ++i) {
    const size_t k = static_cast<size_t>(i);
    layout << i << " " << model.layout.names[k] << " " << model.layout.offset[k] << " " << model.layout.scale[k] << "\n";
  }
  writeFileAtomically(dir + "/layout.txt", layout.str());
  if (!curve_csv.empty()) writeFileAtomically(dir + "/learning_curve.csv", curve_csv);
  if (!summary_json.empty()) {
    nlohmann::json j = nlohmann::json::parse(summary_json);
    j["model"] = contentHash(bytes);
    writeFileAtomically(dir + "/summary.json", j.dump(2) + "\n");
  }
  writeFileAtomically(dir + "/" + kModelFile, bytes);  // the commit point
}

DeepPolicy loadDeepPolicy(const std::string& dir) {
  const std::string path = dir + "/" + kModelFile;
  std::string bytes;
  if (!readText(path, bytes)) throw ModelError("cannot read " + path + " (not a deep policy directory?)");
  DeepPolicy p;
  p.model = decodeModel(bytes, path);
  p.setup = deepSetupFromYaml(p.model.config_yaml, path + " [config]");
  const DeepPerception perception(p.setup.sim, p.setup.tracker, p.setup.deep.observation,
                                  decisionLimit(p.setup.sim, p.setup.deep.dqn));
  checkLayout(p.model.layout, perception.layout(), path);
  std::string summary;
  if (readText(dir + "/summary.json", summary)) {
    try {
      const nlohmann::json j = nlohmann::json::parse(summary);
      if (j.value("model", std::string()) == contentHash(bytes)) p.summary_json = summary;
    } catch (const std::exception&) {
    }
  }
  return p;
}

DeepController::DeepController(const DeepModel& model, const DeepSetup& setup)
    : encoder_(setup.deep.observation, setup.sim.sonar.max_range, decisionLimit(setup.sim, setup.deep.dqn)),
      q_(model.net), mask_(setup.deep.dqn.actionMask()), first_sonar_(firstFrontSonar(setup.sim)) {
  if (setup.deep.observation.image) {
    throw ModelError("this deep model looks at the camera image, which a learning::Observation does not carry");
  }
  if (setup.deep.dqn.action_repeat != 1) {
    throw ModelError("this deep model decides every " + std::to_string(setup.deep.dqn.action_repeat) +
                     " control periods; the controller decides every period");
  }
  checkLayout(model.layout, encoder_.layout(), "deep controller");
  x_.assign(static_cast<size_t>(encoder_.size()), 0.0f);
}

void DeepController::reset() {
  encoder_.reset();
  last_action_ = -1;
}

int DeepController::act(const Observation& obs, std::mt19937_64&) {
  if (static_cast<int>(obs.ranges.size()) < first_sonar_ + kFrontSonars) {
    throw std::invalid_argument("the deep controller needs the 7 front sonar ranges");
  }
  SensorFrame f;
  f.detection = obs.detection;
  f.vision_state = obs.vision;
  f.front_ranges = obs.ranges.data() + first_sonar_;
  encoder_.observe(f, last_action_, x_.data());
  last_action_ = q_.greedy(x_.data(), mask_);
  return last_action_;
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
