// yamabico_train_deep: trains the deep Q-learner from scratch (learning::deep::trainDeep) and writes a
// deep policy directory.
#include <sys/stat.h>

#include <csignal>
#include <cstdlib>
#include <sstream>

#include "deep_cli.h"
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
  std::vector<std::string> sets;  // --set KEY=VALUE may repeat: taken out before the common parser
  std::vector<char*> rest = cli::takeSets(argc, argv, sets);
  return cli::run(kUsage, [&] {
    const cli::Args args(static_cast<int>(rest.size()), rest.data(),
                         {"seed", "out", "config", "config-dir", "envs", "threads", "max-decisions", "max-seconds", "init"});
    deep::DeepSetup setup = cli::loadDeepSetup(args, sets);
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
                     {"threads", t.threads},
                     {"checks", s.checks},
                     {"kept_decisions", s.kept_decisions},
                     {"kept_check", s.kept_check}};
    const deep::DeepModel model = deep::makeModel(r, setup);
    writeFileAtomically(out + "/learning_curve.csv", deep::curveCsv(r.curve));
    const std::string plot = cli::shareDir() + "/../../lib/yamabico_rl/yamabico_plot";
    struct stat st;
    if (stat(plot.c_str(), &st) == 0) {
      const std::string cmd = "'" + plot + "' '" + out + "/learning_curve.csv' --out '" + out + "/learning_curve.png' >/dev/null";
      if (std::system(cmd.c_str()) != 0) std::cerr << "train_deep: could not draw learning_curve.png\n";
    }
    // the model last: whoever waits for it finds the whole directory
    deep::saveDeepPolicy(out, model, j.dump(), "");
    j["policy"] = out;
    std::cout << j.dump() << std::endl;
    return 0;
  });
}
