// yamabico_train: the paper's whole procedure in one process (learning::train): exploration ->
// Kohonen map -> Q-learning, until the success rate exceeds the target; or, with --init DIR, learning
// continued from a policy (learning::learn). Writes a policy directory.
#include <chrono>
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
    "usage: yamabico train [--seed S] [--out DIR] [--config TRAIN_YAML] [--workers W] [--batch B] [--init DIR]\n"
    "                      [--max-seconds S] [--max-episodes N] [--config-dir DIR] [--profile P]\n"
    "  --out DIR         policy directory to write (default: policy)\n"
    "  --workers W       threads running a batch's episodes (the table does not depend on W)\n"
    "  --batch B         episodes per batch on a frozen table (0: W; 1: every decision updates at once)\n"
    "  --config FILE     trainer parameters (default: config/train.yaml)\n"
    "  --config-dir DIR  where sim.yaml, tracker.yaml, quantizer.yaml, som.yaml are read (default: the package's)\n"
    "  --profile P[,Q]   lay DIR/profiles/P/ over those files and train.yaml (paper: the paper's simulation;\n"
    "                    onestep: the paper's learning rule; docs/PAPER.md)\n"
    "  --init DIR        continue learning from the policy in DIR (any kind): no exploration, no new map; its\n"
    "                    map and perception (tracker, quantizer, som of its config.yaml), the simulator and\n"
    "                    the learning parameters of the config files above; the stop rule and the limits as\n"
    "                    in a fresh run (--max-episodes N: N more episodes)\n";

static volatile bool g_stop = false;
static void onSignal(int) { g_stop = true; }

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"seed", "out", "config", "workers", "batch", "max-seconds", "max-episodes", "config-dir", "profile", "init"});
    learning::TrainSetup setup = learning::loadTrainSetup(cli::configSet(args), args.str("config"));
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

    const auto progress = [](const std::string& line) { std::cerr << line << std::endl; };
    learning::TrainResult r{sonar::KohonenMap(setup.som.grid), nullptr,
                            learning::EpisodeLog(setup.train.window, setup.train.target_success), {}};
    std::string init_kind;
    if (args.has("init")) {
      // The policy's perception (its states are defined by it); the world and the learning of this run.
      const std::string init = args.str("init");
      learning::PolicyWithSetup p = learning::loadPolicyWithSetup(init, cli::configSet(args), {vision::kNumVisionStates, 0});
      if (p.recorded) {
        if (learning::trainSetupToYaml({setup.sim, p.setup.tracker, p.setup.quantizer, p.setup.som, setup.train}) !=
            learning::trainSetupToYaml(setup)) {
          std::cerr << "train: --init " << init << ": its recorded tracker, quantizer and som parameters are used (they "
                    << "define its states), not those of the config files\n";
        }
        setup.tracker = p.setup.tracker;
        setup.quantizer = p.setup.quantizer;
        setup.som = p.setup.som;
      }
      setup.sim.seed = setup.train.seed;  // one seed for everything, as in a fresh run
      r.policy = std::move(p.loaded.policy);
      r.map = r.policy->map();
      init_kind = r.policy->kind();
      const learning::Perception prototype(setup.tracker, sonar::SonarQuantizer(r.map, setup.quantizer));
      progress("train: continuing the " + init_kind + " policy of " + init);
      const auto t0 = std::chrono::steady_clock::now();
      learning::learn(setup, prototype, *r.policy, r.log, r.summary, progress, &g_stop);
      r.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } else {
      r = learning::train(setup, progress, &g_stop);
    }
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
    if (args.has("init")) summary.update({{"init", args.str("init")}, {"init_kind", init_kind}});
    if (args.has("profile")) summary["profile"] = args.str("profile");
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
