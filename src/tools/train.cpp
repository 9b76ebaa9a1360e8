// yamabico_train: the paper's whole procedure in one process (learning::train): exploration ->
// Kohonen map -> Q-learning, until the success rate exceeds the target. Writes a policy directory.
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/learning/trainer.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico train [--seed S] [--out DIR] [--config TRAIN_YAML] [--workers W] [--batch B]\n"
    "                      [--max-seconds S] [--max-episodes N] [--config-dir DIR]\n"
    "  --out DIR         policy directory to write (default: policy)\n"
    "  --workers W       threads running a batch's episodes (the table does not depend on W)\n"
    "  --batch B         episodes per batch on a frozen table (0: W; 1: every decision updates at once)\n"
    "  --config FILE     trainer parameters (default: config/train.yaml)\n"
    "  --config-dir DIR  where sim.yaml, tracker.yaml, quantizer.yaml, som.yaml are read (default: the package's)\n";

static volatile bool g_stop = false;
static void onSignal(int) { g_stop = true; }

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"seed", "out", "config", "workers", "batch", "max-seconds", "max-episodes", "config-dir"});
    const std::string config_dir = args.str("config-dir", cli::shareDir() + "/config");
    learning::TrainSetup setup = learning::loadTrainSetup(config_dir, args.str("config", config_dir + "/train.yaml"));
    if (args.has("seed")) setup.train.seed = static_cast<int>(args.integer("seed", 1));
    if (args.has("workers")) setup.train.workers = static_cast<int>(args.integer("workers", 1));
    if (args.has("batch")) setup.train.batch = static_cast<int>(args.integer("batch", 0));
    if (args.has("max-seconds")) setup.train.max_seconds = args.number("max-seconds", 600);
    if (args.has("max-episodes")) setup.train.max_episodes = args.integer("max-episodes", 1);
    checkParams(setup.train);
    if (setup.train.workers > setup.train.batchSize()) {
      std::cerr << "train: a batch of " << setup.train.batchSize() << " episode(s) keeps only "
                << setup.train.batchSize() << " of the " << setup.train.workers
                << " workers busy; --batch " << setup.train.workers << " or more uses them all (docs/LEARNING_ROUNDS.md, \"Both cores\")"
                << std::endl;
    }
    const std::string out = args.str("out", "policy");
    // The policy directory and its parents (config/policies/ on a fresh checkout), before training:
    // a bad --out fails at once, not after the run.
    makeDirectories(out);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    const learning::TrainResult r =
        learning::train(setup, [](const std::string& line) { std::cerr << line << std::endl; }, &g_stop);
    const learning::TrainSummary& s = r.summary;
    nlohmann::json summary = r.log.summary();
    summary.update({{"steps", s.steps},
                    {"exploration_steps", s.exploration_steps},
                    {"wall_s", s.wall_s},
                    {"exploration_s", s.exploration_s},
                    {"som_s", s.som_s},
                    {"learning_s", s.learning_s},
                    {"steps_per_s", s.steps_per_s},
                    {"som_quantization_error", s.som_quantization_error},
                    {"som_topographic_error", s.som_topographic_error},
                    {"kind", r.policy->kind()},
                    {"seed", setup.train.seed},
                    {"workers", setup.train.workers},
                    {"batch", setup.train.batchSize()}});
    writeFileAtomically(out + "/learning_curve.csv", r.log.curveCsv());
    const std::string plot = cli::shareDir() + "/../../lib/yamabico_rl/yamabico_plot";
    struct stat st;
    if (stat(plot.c_str(), &st) == 0) {
      const std::string cmd = "'" + plot + "' '" + out + "/learning_curve.csv' --out '" + out + "/learning_curve.png' >/dev/null";
      if (std::system(cmd.c_str()) != 0) std::cerr << "train: could not draw learning_curve.png\n";
    }
    // The policy last: whoever waits for its commit file finds the whole directory.
    r.policy->save(out, learning::trainSetupToYaml(setup), summary.dump(2) + "\n");
    nlohmann::json last{{"episodes", s.episodes}, {"steps", s.steps}, {"wall_s", s.wall_s},
                        {"success_rate", s.success_rate}, {"best_success_rate", s.best_success_rate},
                        {"steps_per_s", s.steps_per_s}, {"reached_target", s.reached}, {"policy", out}};
    std::cout << last.dump() << "\n";
    return s.reached ? 0 : 3;
  });
}
