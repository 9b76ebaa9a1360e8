// yamabico_scenarios: writes N seeded random scenarios in the scenario file format.
#include "cli.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico scenarios --count N --seed S --out FILE [--config SIM_YAML] [--config-dir DIR]\n"
    "                          [--profile P] [--verbose]\n"
    "  random scenarios from the generator of the sim config (scenarios/* keys), in the scenario file format;\n"
    "  --verbose: one JSON line per scenario (its kind as evaluate's by_kind, obstacle between, in the path,\n"
    "  visible share of the target)\n"
    YAMABICO_CONFIG_SET_USAGE;

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"count", "seed", "out", "config", "config-dir", "profile"}, {"verbose"});
    if (!args.has("count") || !args.has("out")) throw cli::UsageError("--count and --out are required");
    const long long count = args.integer("count", 0);
    if (count < 1 || count > 10000000) throw cli::UsageError("--count must be in [1, 10000000]");
    const long long seed = args.integer("seed", 1);
    if (seed < 0) throw cli::UsageError("--seed must not be negative");
    const sim::SimConfig config = cli::loadSimConfig(args);
    sim::ScenarioGenerator gen(config, static_cast<uint64_t>(seed));
    std::vector<sim::Scenario> v;
    long long between = 0, in_path = 0, hidden = 0;
    for (long long i = 0; i < count; ++i) {
      v.push_back(gen.next());
      const bool b = sim::obstacleBetween(v.back(), config), p = sim::obstacleInPath(v.back(), config);
      const double share = sim::visibleShare(v.back(), config);
      between += b;
      in_path += p;
      hidden += share == 0.0;
      if (args.has("verbose")) {
        std::cout << nlohmann::json{{"scenario", i}, {"kind", sim::scenarioKindName(sim::scenarioKind(v.back(), config))},
                                    {"obstacle_between", b}, {"obstacle_in_path", p}, {"visible_share", share}}.dump()
                  << "\n";
      }
    }
    sim::saveScenarios(args.str("out"), v);
    nlohmann::json j{{"scenarios", count}, {"seed", seed}, {"obstacle_between", between},
                     {"obstacle_in_path", in_path}, {"target_hidden", hidden}, {"out", args.str("out")}};
    std::cout << j.dump() << "\n";
    return 0;
  });
}
