// yamabico_train_deep: trains the deep Q-learner from scratch (learning::deep::trainDeep) and writes a
// deep policy directory.
#include <csignal>
#include <cstring>
#include <sstream>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/deep/deep_trainer.h"

using namespace yamabico_rl;
namespace deep = yamabico_rl::learning::deep;

static const char* kUsage =
    "usage: yamabico_train_deep [--seed S] [--out DIR] [--config DEEP_YAML] [--config-dir DIR]\n"
    "                           [--envs E] [--threads T] [--max-decisions N] [--max-seconds S]\n"
    "                           [--init DIR] [--set KEY=VALUE]...\n"
    "  --out DIR         deep policy directory to write (default: policy_deep)\n"
    "  --config FILE     the learner's parameters (default: config/deep.yaml)\n"
    "  --config-dir DIR  where sim.yaml and tracker.yaml are read (default: the package's)\n"
    "  --envs E          simulated robots collecting in lockstep (the result depends on E)\n"
    "  --threads T       collector threads beside the learner (the result does not depend on T)\n"
    "  --init DIR        start from that deep policy's weights (same layout and network)\n"
    "  --set KEY=VALUE   override one key of the learner's parameters (e.g. dqn/n_step=5)\n";

static volatile bool g_stop = false;
static void onSignal(int) { g_stop = true; }

int main(int argc, char** argv) {
  // --set KEY=VALUE may repeat: taken out before the common parser sees the rest
  std::vector<std::string> sets;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
      sets.push_back(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  return cli::run(kUsage, [&] {
    const cli::Args args(static_cast<int>(rest.size()), rest.data(),
                         {"seed", "out", "config", "config-dir", "envs", "threads", "max-decisions", "max-seconds", "init"});
    const std::string config_dir = args.str("config-dir", cli::shareDir() + "/config");
    const std::string deep_yaml = args.str("config", config_dir + "/deep.yaml");
    YAML::Node root;
    try {
      root = YAML::LoadFile(deep_yaml);
    } catch (const YAML::Exception& e) {
      throw ParamError("cannot read config '" + deep_yaml + "': " + e.what());
    }
    if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
    for (const std::string& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set expects KEY=VALUE, got '" + s + "'");
      const std::vector<std::string> parts = splitParamName(s.substr(0, eq));
      YAML::Node node = root;
      for (size_t i = 0; i + 1 < parts.size(); ++i) {
        if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
        YAML::Node child = node[parts[i]];
        node.reset(child);
      }
      node[parts.back()] = YAML::Load(s.substr(eq + 1));
    }
    deep::DeepSetup setup;
    loadYamlParams(config_dir + "/sim.yaml", setup.sim);
    setup.sim.check();
    loadYamlParams(config_dir + "/tracker.yaml", setup.tracker);
    readYamlParams(root, setup.deep, deep_yaml + (sets.empty() ? "" : " with --set"));
    deep::DeepTrainConfig& t = setup.deep.train;
    if (args.has("seed")) t.seed = static_cast<int>(args.integer("seed", 1));
    if (args.has("envs")) t.envs = static_cast<int>(args.integer("envs", 8));
    if (args.has("threads")) t.threads = static_cast<int>(args.integer("threads", 1));
    if (args.has("max-decisions")) t.max_decisions = args.integer("max-decisions", 1);
    if (args.has("max-seconds")) t.max_seconds = args.number("max-seconds", 600);
    setup.deep.check();
    const std::string out = args.str("out", "policy_deep");
    makeDirectories(out);  // a bad --out fails now, not after the run
    std::unique_ptr<deep::MlpParams> init;
    if (args.has("init")) init = std::make_unique<deep::MlpParams>(deep::loadDeepPolicy(args.str("init")).model.net);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    const deep::DeepTrainResult r =
        deep::trainDeep(setup, [](const std::string& line) { std::cerr << line << std::endl; }, &g_stop, init.get());
    const deep::DeepTrainSummary& s = r.summary;
    nlohmann::json j{{"learner", "deep"},
                     {"episodes", s.episodes},
                     {"decisions", s.decisions},
                     {"steps", s.steps},
                     {"updates", s.updates},
                     {"wall_s", s.wall_s},
                     {"cpu_s", s.cpu_s},
                     {"collect_cpu_s", s.collect_s},
                     {"learn_cpu_s", s.learn_s},
                     {"steps_per_s", s.steps_per_s},
                     {"updates_per_s", s.updates_per_s},
                     {"success_rate", s.success_rate},
                     {"best_success_rate", s.best_success_rate},
                     {"last_loss", s.last_loss},
                     {"final_exploration", s.final_epsilon},
                     {"stopped_by_time", s.stopped_by_time},
                     {"load_average", s.load_average},
                     {"inputs", r.layout.size()},
                     {"parameters", r.net.parameterCount()},
                     {"seed", t.seed},
                     {"envs", t.envs},
                     {"threads", t.threads}};
    const deep::DeepModel model = deep::makeModel(r, setup);
    deep::saveDeepPolicy(out, model, j.dump(), deep::curveCsv(r.curve));
    j["policy"] = out;
    std::cout << j.dump() << std::endl;
    return 0;
  });
}
