// yamabico_explore: drives the simulated robot with random wheel commands (the exploration node's
// sim::RandomExplorer) as fast as the core runs, and writes the 7 front sonar ranges of every step.
#include <chrono>

#include "cli.h"
#include "yamabico_rl/sim/explorer.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"
#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/sonar_state.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico explore --steps N --seed S --out FILE.csv [--config SIM_YAML] [--front 7]\n"
    "                        [--config-dir DIR] [--profile P]\n"
    "  random exploration; one CSV row per control period: the front sonar ranges d0..d6 [m]\n"
    YAMABICO_CONFIG_SET_USAGE;

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"steps", "seed", "out", "config", "front", "config-dir", "profile"});
    if (!args.has("steps") || !args.has("out")) throw cli::UsageError("--steps and --out are required");
    const long long steps = args.integer("steps", 0);
    if (steps < 1 || steps > 100000000) throw cli::UsageError("--steps must be in [1, 100000000]");
    const long long seed = args.integer("seed", 1);
    if (seed < 0) throw cli::UsageError("--seed must not be negative");
    sim::SimConfig config = cli::loadSimConfig(args);
    config.seed = seed;
    const int front = static_cast<int>(args.integer("front", 7));
    if (front < 1 || front > config.sonar.count) throw cli::UsageError("--front must be in [1, sonar count]");

    sonar::QuantizerConfig quantizer;
    cli::configSet(args).load("quantizer.yaml", quantizer, /*allow_unknown=*/true);
    const auto t0 = std::chrono::steady_clock::now();
    sim::World world(config);
    sim::ScenarioGenerator scenarios(config, static_cast<uint64_t>(seed));
    sim::ExplorerConfig ec;
    sim::RandomExplorer explorer(ec, static_cast<uint64_t>(seed) ^ 0x9e3779b97f4a7c15ULL);
    world.reset(scenarios.next());
    // Row by row, each flushed (5 significant digits): a killed run leaves a file of whole rows.
    sonar::ExplorationRecorder csv(args.str("out"), front, sonar::ExplorationRecorder::Open::kNew, 5);
    std::vector<double> ranges;
    long long episodes = 1, near = 0;
    for (long long s = 0; s < steps; ++s) {
      const sim::StepResult r = world.step(explorer.next());
      world.sonarRanges(ranges);
      csv.append(ranges.data());
      // The quantizer's own zone rule (config/quantizer.yaml's D_T; a reading at D_T is near).
      if (front >= sonar::kFrontSonars) {
        near += sonar::applyReadingRules(ranges.data() + quantizer.first_sonar, quantizer.near_threshold,
                                         config.sonar.max_range).occupied != 0;
      }
      if (r.outcome != sim::Outcome::None) {
        world.reset(scenarios.next());
        explorer.restart();
        ++episodes;
      }
      if ((s + 1) % 100000 == 0) std::cerr << "explore: " << (s + 1) << " / " << steps << " steps\n";
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j{{"steps", steps}, {"episodes", episodes}, {"near_zone_share", double(near) / double(steps)},
                     {"seconds", secs}, {"out", args.str("out")}};
    std::cout << j.dump() << "\n";
    return 0;
  });
}
