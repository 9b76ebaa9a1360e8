// yamabico_train: the paper's whole procedure in one process (learning::train): exploration ->
// Kohonen map -> Q-learning, until the success rate exceeds the target; or, with --init DIR, learning
// continued from a policy (learning::learn); or, with --learner deep, the deep Q-learner from scratch
// (learning::deep::trainDeep). Writes a policy directory.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>

#include "cli.h"
#include "deep_cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/learning/deep/deep_trainer.h"
#include "yamabico_rl/sonar/som_file.h"
#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/learning/trainer.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico train [--learner table|deep] [--seed S] [--out DIR] [--config FILE] [--config-dir DIR]\n"
    "                      [--profile P] [--max-seconds S] [--init DIR]\n"
    "       table (default): [--workers W] [--batch B] [--max-episodes N]\n"
    "       deep: [--envs E] [--threads T] [--max-decisions N] [--map MAP] [--set KEY=VALUE]...\n"
    "  --out DIR         policy directory to write (default: policy)\n"
    "  --config FILE     the learner's parameters (default: config/train.yaml; deep: config/deep.yaml)\n"
    "  --config-dir DIR  where sim.yaml, tracker.yaml, quantizer.yaml, som.yaml are read (default: the package's)\n"
    "  --profile P[,Q]   lay DIR/profiles/P/ over those files and train.yaml (paper: the paper's simulation;\n"
    "                    onestep: the paper's learning rule; docs/PAPER.md)\n"
    "  table: the paper's procedure (exploration, Kohonen map, Q-learning over the 2,464 states)\n"
    "  --workers W       threads running a batch's episodes (the table does not depend on W)\n"
    "  --batch B         episodes per batch on a frozen table (0: W; 1: every decision updates at once)\n"
    "  --init DIR        continue learning from the table policy in DIR: no exploration, no new map; its\n"
    "                    map and perception (tracker, quantizer, som of its config.yaml), the simulator and\n"
    "                    the learning parameters of the config files above; the stop rule and the limits as\n"
    "                    in a fresh run (--max-episodes N: N more episodes)\n"
    "  deep: the deep Q-learner over the robot's own readings (docs/DEEP.md)\n"
    "  --envs E          simulated robots collecting in lockstep (the result depends on E)\n"
    "  --threads T       collector threads beside the learner (the result does not depend on T)\n"
    "  --map MAP         the Kohonen map the sonar_quantizer runs beside the policy (default: config/maps/default_12x8.map)\n"
    "  --init DIR        start from that deep policy's weights (same layout and network)\n"
    "  --set KEY=VALUE   override one key of deep.yaml (e.g. dqn/n_step=20); repeatable\n";

static volatile bool g_stop = false;
static void onSignal(int) { g_stop = true; }

namespace {

/** The deep Q-learner from scratch; the JSON last line has the table trainer's keys. */
int trainDeepPolicy(const cli::Args& args, const std::vector<std::string>& sets) {
  namespace deep = learning::deep;
  for (const char* table_only : {"workers", "batch", "max-episodes"}) {
    if (args.has(table_only)) throw cli::UsageError(std::string("--") + table_only + " is the table's; see --help");
  }
  deep::DeepSetup setup = cli::loadDeepSetup(args, sets);
  deep::DeepTrainConfig& t = setup.deep.train;
  if (args.has("seed")) t.seed = static_cast<int>(args.integer("seed", 1));
  if (args.has("envs")) t.envs = static_cast<int>(args.integer("envs", 8));
  if (args.has("threads")) t.threads = static_cast<int>(args.integer("threads", 1));
  if (args.has("max-decisions")) t.max_decisions = args.integer("max-decisions", 1);
  if (args.has("max-seconds")) t.max_seconds = args.number("max-seconds", 600);
  setup.deep.check();
  const sonar::KohonenMap map = sonar::loadSomMap(args.str("map", cli::configSet(args).path("maps/default_12x8.map")));
  const std::string out = args.str("out", "policy");
  makeDirectories(out);  // a bad --out fails now, not after the run
  std::unique_ptr<deep::MlpParams> init;
  if (args.has("init")) {
    const learning::LoadedPolicy p = learning::loadPolicy(args.str("init"));
    const auto* d = dynamic_cast<const deep::DeepPolicy*>(p.policy.get());
    if (!d) throw cli::UsageError("--init " + args.str("init") + " is not a deep policy");
    init = std::make_unique<deep::MlpParams>(d->model().net);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  const deep::DeepTrainResult r =
      deep::trainDeep(setup, [](const std::string& line) { std::cerr << line << std::endl; }, &g_stop, init.get());
  const deep::DeepTrainSummary& s = r.summary;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : s.checks) checks.push_back({c.first, c.second});
  const nlohmann::json summary{{"kind", "deep"},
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
                               {"checks", checks},
                               {"kept_decisions", s.kept_decisions},
                               {"kept_check", s.kept_check},
                               {"profile", args.str("profile")}};
  const deep::DeepPolicy policy(deep::makeModel(r, setup), map);
  writeFileAtomically(out + "/learning_curve.csv", deep::curveCsv(r.curve));
  const std::string plot = cli::shareDir() + "/../../lib/yamabico_rl/yamabico_plot";
  struct stat st;
  if (stat(plot.c_str(), &st) == 0) {
    const std::string cmd = "'" + plot + "' '" + out + "/learning_curve.csv' --out '" + out + "/learning_curve.png' >/dev/null";
    if (std::system(cmd.c_str()) != 0) std::cerr << "train: could not draw learning_curve.png\n";
  }
  // The policy last: whoever waits for its commit file finds the whole directory.
  policy.save(out, "", summary.dump(2) + "\n");
  nlohmann::json last{{"episodes", s.episodes}, {"steps", s.steps}, {"wall_s", s.wall_s},
                      {"success_rate", s.success_rate}, {"best_success_rate", s.best_success_rate},
                      {"steps_per_s", s.steps_per_s}, {"reached_target", !s.stopped_by_time}, {"policy", out},
                      {"learner", "deep"}, {"decisions", s.decisions}, {"updates", s.updates},
                      {"load_average", s.load_average}, {"kept_check", s.kept_check}};
  std::cout << last.dump() << "\n";
  return s.stopped_by_time ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sets;  // --set KEY=VALUE may repeat: taken out before the common parser
  std::vector<char*> rest = cli::takeSets(argc, argv, sets);
  return cli::run(kUsage, [&] {
    const cli::Args args(static_cast<int>(rest.size()), rest.data(),
                         {"learner", "seed", "out", "config", "workers", "batch", "max-seconds", "max-episodes",
                          "config-dir", "profile", "init", "envs", "threads", "max-decisions", "map"});
    const std::string learner = args.str("learner", "table");
    if (learner == "deep") return trainDeepPolicy(args, sets);
    if (learner != "table") throw cli::UsageError("--learner is table or deep, not '" + learner + "'");
    for (const char* deep_only : {"envs", "threads", "max-decisions", "map"}) {
      if (args.has(deep_only)) throw cli::UsageError(std::string("--") + deep_only + " is the deep learner's (--learner deep)");
    }
    if (!sets.empty()) throw cli::UsageError("--set is the deep learner's (--learner deep)");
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
      if (!r.policy->learnsOnline()) {
        throw cli::UsageError("--init " + init + " holds a " + r.policy->kind() + " policy, which this learner does not "
                              "continue; --learner " + r.policy->kind() + " --init " + init + " starts from its weights");
      }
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
