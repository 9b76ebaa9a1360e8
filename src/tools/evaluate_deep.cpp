// yamabico_evaluate_deep: runs a deep policy greedily, without learning, on every scenario of a file;
// the same JSON as yamabico_evaluate.
#include <algorithm>
#include <map>
#include <string>
#include <thread>

#include "cli.h"
#include "yamabico_rl/learning/deep/deep_policy.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;
namespace deep = yamabico_rl::learning::deep;

namespace {
struct Tally {
  long long n = 0, success = 0, collision = 0;
  void add(sim::Outcome o) {
    ++n;
    success += o == sim::Outcome::Success;
    collision += o == sim::Outcome::Collision;
  }
  nlohmann::json json() const {
    const double m = static_cast<double>(std::max(1LL, n));
    return {{"scenarios", n}, {"success_rate", success / m}, {"collision_rate", collision / m}};
  }
};
}  // namespace

static const char* kUsage =
    "usage: yamabico_evaluate_deep --policy DIR --scenarios FILE [--threads N] [--sim SIM_YAML] [--verbose]\n"
    "  the deep policy, greedy, on every scenario; the simulator and perception configured as it was\n"
    "  trained. The JSON is yamabico_evaluate's (by_kind, between_by_shape). --threads N shares the\n"
    "  scenarios out (the outcomes do not depend on N). --sim FILE: run in that simulator instead of the\n"
    "  one it was trained in (a transfer test; the sonar must keep its range). --verbose: one JSON line\n"
    "  per scenario.\n";

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"policy", "scenarios", "threads", "sim"}, {"verbose"});
    if (!args.has("scenarios")) throw cli::UsageError("--scenarios FILE is required");
    if (!args.has("policy")) throw cli::UsageError("--policy DIR is required");
    const std::string dir = args.str("policy");
    const deep::DeepPolicy policy = deep::loadDeepPolicy(dir);
    deep::DeepSetup setup = policy.setup;
    if (args.has("sim")) {
      sim::SimConfig other;
      loadYamlParams(args.str("sim"), other);
      other.check();
      if (other.sonar.max_range != setup.sim.sonar.max_range || other.camera.width != setup.sim.camera.width ||
          other.camera.height != setup.sim.camera.height) {
        throw ParamError(args.str("sim") + ": another sonar range or camera size than the policy was trained with");
      }
      setup.sim = other;
    }
    const auto scenarios = sim::loadScenarios(args.str("scenarios"), setup.sim);
    const int threads = static_cast<int>(std::max(1LL, args.integer("threads", 1)));
    const unsigned mask = setup.deep.dqn.actionMask();
    std::vector<learning::EpisodeResult> results(scenarios.size());
    auto run = [&](int t) {
      deep::DeepEnv env(setup.sim, setup.tracker, setup.deep);
      deep::QFunction q(policy.model.net);
      for (size_t i = static_cast<size_t>(t); i < scenarios.size(); i += static_cast<size_t>(threads)) {
        results[i] = deep::runGreedyEpisode(env, q, mask, scenarios[i]);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& th : pool) th.join();

    long long success = 0, collision = 0, timeout = 0, wall = 0, obstacle = 0;
    double steps = 0, ratio = 0;
    Tally by_kind[sim::kNumScenarioKinds];
    std::map<std::string, Tally> between_by_shape;
    for (size_t i = 0; i < scenarios.size(); ++i) {
      const learning::EpisodeResult& r = results[i];
      success += r.outcome == sim::Outcome::Success;
      collision += r.outcome == sim::Outcome::Collision;
      timeout += r.outcome == sim::Outcome::Timeout;
      wall += r.outcome == sim::Outcome::Collision && r.touched_wall;
      obstacle += r.outcome == sim::Outcome::Collision && r.touched_obstacle;
      steps += r.steps;
      ratio += r.path_length / r.shortest;
      const sim::ScenarioKind kind = sim::scenarioKind(scenarios[i], setup.sim);
      const std::string shape = sim::shapeName(scenarios[i].obstacle.shape);
      by_kind[static_cast<int>(kind)].add(r.outcome);
      if (kind != sim::ScenarioKind::Clear) between_by_shape[shape].add(r.outcome);
      if (args.has("verbose")) {
        std::cout << nlohmann::json{{"scenario", i}, {"kind", sim::scenarioKindName(kind)}, {"shape", shape},
                                    {"outcome", sim::outcomeName(r.outcome)}, {"steps", r.steps},
                                    {"decisions", r.decisions}, {"path_ratio", r.path_length / r.shortest}}
                         .dump()
                  << "\n";
      }
    }
    const double n = static_cast<double>(std::max<size_t>(1, scenarios.size()));
    nlohmann::json j{{"scenarios", scenarios.size()}, {"controller", "deep"}, {"temperature", 0.0},
                     {"success_rate", success / n}, {"collision_rate", collision / n}, {"timeout_rate", timeout / n},
                     {"wall_collision_rate", wall / n}, {"obstacle_collision_rate", obstacle / n},
                     {"mean_steps", steps / n}, {"mean_path_ratio", ratio / n}};
    for (int k = 0; k < sim::kNumScenarioKinds; ++k) {
      j["by_kind"][sim::scenarioKindName(static_cast<sim::ScenarioKind>(k))] = by_kind[k].json();
    }
    j["between_by_shape"] = nlohmann::json::object();
    for (const auto& kv : between_by_shape) j["between_by_shape"][kv.first] = kv.second.json();
    j["policy"] = dir;
    std::cout << j.dump() << "\n";
    return 0;
  });
}
