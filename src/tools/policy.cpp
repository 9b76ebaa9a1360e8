// yamabico_policy: a policy directory read and written through the C++ loader and saver, for scripts (the
// Python tools read policies through it instead of parsing the files themselves).
#include <fstream>
#include <sstream>

#include "cli.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico policy info DIR                   the policy's kind, dimensions, map and record (JSON)\n"
    "       yamabico policy values DIR                 info, and the 9 action values of every combined state\n"
    "       yamabico policy write-table --from DIR --values FILE --out DIR [--set SECTION/KEY=VALUE]...\n"
    "  values: a table's own rows; another kind's values as it computes them on each state's representative\n"
    "  observation (learning::representativeObservation). write-table: a table policy with the rows of FILE\n"
    "  (JSON: {\"values\": [[9 numbers] per state]}) and the map and recorded config of --from (a table policy),\n"
    "  the config changed by each --set (e.g. train/learning/repeat_until_change=false); saved atomically.\n";

namespace {

nlohmann::json mapJson(const sonar::KohonenMap& map, const std::string& file) {
  const Eigen::MatrixXd w = map.weights();
  nlohmann::json prototypes = nlohmann::json::array();
  for (Eigen::Index n = 0; n < w.rows(); ++n) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index i = 0; i < w.cols(); ++i) row.push_back(w(n, i));
    prototypes.push_back(row);
  }
  return {{"file", file},      {"cols", map.cols()},         {"rows", map.rows()},
          {"nodes", map.nodeCount()}, {"max_range", map.maxRange()}, {"prototypes", prototypes}};
}

nlohmann::json info(const learning::LoadedPolicy& p) {
  const learning::Policy& policy = *p.policy;
  const int sonar_states = policy.map().nodeCount() + sonar::kNearCodes;
  nlohmann::json names = nlohmann::json::array(), allowed = nlohmann::json::array();
  for (int a = 0; a < learning::kNumActions; ++a) {
    names.push_back(learning::actionName(a));
    if ((policy.actionMask() >> a) & 1u) allowed.push_back(a);
  }
  nlohmann::json j{{"dir", p.dir},
                   {"kind", policy.kind()},
                   {"vision_states", vision::kNumVisionStates},
                   {"sonar_states", sonar_states},
                   {"states", vision::kNumVisionStates * sonar_states},
                   {"actions", learning::kNumActions},
                   {"action_names", names},
                   {"allowed_actions", allowed},
                   {"map", mapJson(policy.map(), learning::policyMapFile(p.dir))},
                   {"config_recorded", !p.config_yaml.empty()},
                   {"config_yaml", p.config_yaml},
                   {"describe", nlohmann::json::parse(policy.describe())}};
  j["summary"] = p.summary_json.empty() ? nlohmann::json() : nlohmann::json::parse(p.summary_json, nullptr, false);
  return j;
}

/** The policy with the action mask and learning rule of its record (or the package's defaults). */
learning::PolicyWithSetup load(const std::string& dir) {
  learning::PolicyWithSetup p = learning::loadPolicyWithSetup(dir, "", {vision::kNumVisionStates, 0});
  p.loaded.policy->configure(p.setup.train.learn);
  return p;
}

int infoCommand(const std::string& dir, bool values) {
  learning::PolicyWithSetup p = load(dir);
  nlohmann::json j = info(p.loaded);
  if (values) {
    const learning::Policy& policy = *p.loaded.policy;
    const learning::StateSpace space(vision::kNumVisionStates, policy.map().nodeCount() + sonar::kNearCodes);
    const sonar::SonarQuantizer quantizer(policy.map(), p.setup.quantizer);
    nlohmann::json rows = nlohmann::json::array();
    double v[learning::kNumActions];
    for (int s = 0; s < space.size(); ++s) {
      policy.actionValues(learning::representativeObservation(space, quantizer, p.setup.tracker, s), v);
      rows.push_back(std::vector<double>(v, v + learning::kNumActions));
    }
    j["values"] = rows;
  }
  std::cout << j.dump() << "\n";
  return 0;
}

/** Sets "section/key=value" in the YAML text of a TrainSetup (trainSetupToYaml's layout). */
std::string withSetting(const std::string& yaml, const std::string& setting) {
  const size_t eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set takes SECTION/KEY=VALUE, got '" + setting + "'");
  const std::vector<std::string> path = splitParamName(setting.substr(0, eq));
  if (path.size() < 2) throw cli::UsageError("--set " + setting + ": the key must name its section (sim/..., train/...)");
  YAML::Node root = YAML::Load(yaml);
  YAML::Node node;
  node.reset(root);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (!node[path[i]] || !node[path[i]].IsMap()) throw cli::UsageError("--set " + setting + ": no section '" + path[i] + "'");
    YAML::Node child = node[path[i]];
    node.reset(child);
  }
  if (!node[path.back()]) throw cli::UsageError("--set " + setting + ": no key '" + path.back() + "' there");
  node[path.back()] = YAML::Load(setting.substr(eq + 1));
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << root;
  return em.c_str();
}

int writeTableCommand(const cli::Args& args, const std::vector<std::string>& settings) {
  for (const char* k : {"from", "values", "out"}) {
    if (!args.has(k)) throw cli::UsageError(std::string("write-table needs --") + k);
  }
  const learning::PolicyWithSetup from = load(args.str("from"));
  const auto* table = dynamic_cast<const learning::TablePolicy*>(from.loaded.policy.get());
  if (!table) throw cli::UsageError("--from " + args.str("from") + " is a " + from.loaded.policy->kind() + " policy, not a table");
  std::ifstream in(args.str("values"));
  if (!in) throw std::runtime_error("cannot read " + args.str("values"));
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("values") || !j["values"].is_array()) {
    throw std::runtime_error(args.str("values") + ": not a JSON object with \"values\": [[...], ...]");
  }
  learning::QTable q = table->table();
  const nlohmann::json& rows = j["values"];
  if (static_cast<int>(rows.size()) != q.states()) {
    throw std::runtime_error(args.str("values") + ": " + std::to_string(rows.size()) + " rows, the table has " +
                             std::to_string(q.states()) + " states");
  }
  for (int s = 0; s < q.states(); ++s) {
    const nlohmann::json& row = rows[static_cast<size_t>(s)];
    if (!row.is_array() || static_cast<int>(row.size()) != q.actions()) {
      throw std::runtime_error(args.str("values") + ": row " + std::to_string(s) + " is not " + std::to_string(q.actions()) + " numbers");
    }
    for (int a = 0; a < q.actions(); ++a) {
      if (!row[static_cast<size_t>(a)].is_number()) throw std::runtime_error(args.str("values") + ": row " + std::to_string(s) + " has a non-number");
      q.set(s, a, row[static_cast<size_t>(a)].get<double>());
    }
  }
  std::string config = from.loaded.config_yaml.empty() ? learning::trainSetupToYaml(from.setup) : from.loaded.config_yaml;
  for (const std::string& s : settings) config = withSetting(config, s);
  const learning::TrainSetup checked = learning::trainSetupFromYaml(config, "--set");  // a bad value is refused here
  checked.train.learn.check();
  learning::saveTable(args.str("out"), q, table->map(), vision::kNumVisionStates, config, "");
  std::cout << nlohmann::json{{"out", args.str("out")}, {"states", q.states()}, {"settings", settings}}.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    // --set may repeat: collected here, the rest parsed as usual.
    std::vector<std::string> settings;
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--set") {
        if (i + 1 >= argc) throw cli::UsageError("option --set needs a value");
        settings.push_back(argv[++i]);
      } else {
        rest.push_back(argv[i]);
      }
    }
    const cli::Args args(static_cast<int>(rest.size()), rest.data(), {"from", "values", "out"});
    const auto& pos = args.positional();
    if (pos.empty()) throw cli::UsageError("which command: info, values or write-table?");
    if (pos[0] == "info" || pos[0] == "values") {
      if (pos.size() != 2) throw cli::UsageError(pos[0] + " takes one policy directory");
      return infoCommand(pos[1], pos[0] == "values");
    }
    if (pos[0] == "write-table") return writeTableCommand(args, settings);
    throw cli::UsageError("unknown command '" + pos[0] + "'");
  });
}
