// yamabico_evaluate: runs a controller, without learning, on every scenario of a file.
#include "cli.h"

#include <algorithm>
#include <map>
#include <string>

#include "yamabico_rl/learning/baseline.h"
#include "yamabico_rl/learning/train_setup.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;

namespace {
/** Logs every decision (pose, states, action) of the wrapped controller to stderr. */
class Tracer : public learning::Controller {
 public:
  Tracer(learning::Controller& inner, const sim::World& world) : inner_(inner), world_(world) {}
  void reset() override { inner_.reset(); }
  int act(const learning::Observation& obs, std::mt19937_64& rng) override {
    const int a = inner_.act(obs, rng);
    const sim::Pose2D p = world_.robotPose();
    std::cerr << "  step " << world_.steps() << "  pose (" << p.x << ", " << p.y << ", " << p.theta << ")  vision "
              << vision::stateName(obs.vision) << "  sonar " << sonar::zoneName(obs.sonar_state.zone) << " "
              << obs.sonar << "  state " << obs.state << "  -> " << learning::actionName(a) << "\n";
    return a;
  }

 private:
  learning::Controller& inner_;
  const sim::World& world_;
};

/** Outcomes of a group of scenarios. */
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
    "usage: yamabico evaluate --scenarios FILE [--policy DIR] [--controller learned|baseline]\n"
    "                         [--temperature T] [--seed S] [--config-dir DIR] [--profile P]\n"
    "                         [--sim-config SIM_YAML] [--verbose] [--trace]\n"
    "  learned (default): the policy's table, greedy (T = 0, the default) or Boltzmann sampling at T;\n"
    "  the simulator and perception are configured as the policy was trained.\n"
    "  baseline: the hand-written controller (learning/baseline.h) under the package's configs, or those\n"
    "  of --config-dir (sim.yaml, tracker.yaml, quantizer.yaml, som.yaml, train.yaml).\n"
    "  --profile P[,Q]: lay DIR/profiles/P/ over those configs; a learned policy then runs in their\n"
    "  simulator (sim.yaml with P's overlay) instead of the one it was trained in.\n"
    "  --sim-config FILE: run in this simulator (with the profiles' sim.yaml over it) instead, the\n"
    "  perception staying the policy's (a policy learned under one sonar executed under another).\n"
    "  by_kind: the rates per kind of scenario: clear (the obstacle not between robot and target),\n"
    "  between_visible (between, part of the target in line of sight from the start), between_hidden.\n"
    "  between_by_shape: the same rates of the scenarios with the obstacle between, per obstacle shape.\n"
    "  --seed S (default 1): scenario i's random numbers (Boltzmann sampling, and the greedy choice\n"
    "  among equal Q values, as in an unvisited state) come from (S, i): the same file and seed give the\n"
    "  same outcomes, but a scenario taken out of its file can end differently.\n"
    "  --verbose: one JSON line per scenario; --trace: every decision on stderr.\n";

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"scenarios", "policy", "controller", "temperature", "seed", "config-dir", "profile", "sim-config"}, {"verbose", "trace"});
    if (!args.has("scenarios")) throw cli::UsageError("--scenarios FILE is required");
    const std::string kind = args.str("controller", "learned");
    if (kind != "learned" && kind != "baseline") throw cli::UsageError("--controller is learned or baseline");
    const double temperature = args.number("temperature", 0.0);
    if (temperature < 0) throw cli::UsageError("--temperature must not be negative");
    const ConfigSet configs = cli::configSet(args);
    const std::string policy_dir = args.str("policy", kind == "learned" ? cli::shareDir() + "/config/policies/default" : "");

    // The policy with the configuration it was trained under (the simulator and perception it expects).
    learning::TrainSetup setup;
    std::unique_ptr<learning::Policy> policy;
    if (!policy_dir.empty()) {
      learning::PolicyWithSetup p = learning::loadPolicyWithSetup(policy_dir, configs, {vision::kNumVisionStates, 0});
      setup = p.setup;
      policy = std::move(p.loaded.policy);
    } else {
      setup = learning::loadTrainSetup(configs);
    }
    // Another simulator than the policy's own: --sim-config, or the profiles' (the perception stays).
    std::string simulator = policy ? "recorded" : configs.path("sim.yaml");
    if (args.has("sim-config") || (policy && !configs.profiles().empty())) {
      sim::SimConfig sim_config;
      configs.load("sim.yaml", sim_config, false, args.str("sim-config"));
      sim_config.check();
      setup.sim = sim_config;
      simulator = args.str("sim-config", configs.path("sim.yaml"));
    }
    if (!configs.profiles().empty()) simulator += " + profile " + configs.profiles();
    const sonar::KohonenMap map = policy ? policy->map() : sonar::KohonenMap(setup.som.grid);
    learning::Perception perception(setup.tracker, sonar::SonarQuantizer(map, setup.quantizer));
    const auto scenarios = sim::loadScenarios(args.str("scenarios"), setup.sim);
    sim::World world(setup.sim);

    learning::LearnConfig decision = setup.train.learn;  // the decision structure the policy was trained with
    std::unique_ptr<learning::Controller> controller;
    if (kind == "learned") {
      policy->configure(setup.train.learn);
      policy->checkFits(perception.space());
      learning::ActingMode mode;
      mode.temperature = temperature;
      controller = policy->controller(mode);
    } else {
      controller = std::make_unique<learning::BaselineController>(learning::BaselineConfig(), setup.quantizer.first_sonar);
      decision.repeat_until_change = false;
    }
    const uint64_t seed = static_cast<uint64_t>(args.integer("seed", 1));
    long long success = 0, collision = 0, timeout = 0, wall = 0, obstacle = 0;
    double steps = 0, ratio = 0;
    // per kind of scenario (sim::scenarioKind), and the obstacle-between ones per obstacle shape
    Tally by_kind[sim::kNumScenarioKinds];
    std::map<std::string, Tally> between_by_shape;
    for (size_t i = 0; i < scenarios.size(); ++i) {
      std::mt19937_64 rng(streamSeed(seed, i, kStreamEvaluation));
      Tracer tracer(*controller, world);
      if (args.has("trace")) std::cerr << "scenario " << i << "\n";
      learning::Controller& c = args.has("trace") ? static_cast<learning::Controller&>(tracer) : *controller;
      const learning::EpisodeResult r = learning::runEpisode(world, perception, scenarios[i], c, rng, decision);
      success += r.outcome == sim::Outcome::Success;
      collision += r.outcome == sim::Outcome::Collision;
      const sim::ScenarioKind kind = sim::scenarioKind(scenarios[i], setup.sim);
      const std::string shape = sim::shapeName(scenarios[i].obstacle.shape);
      by_kind[static_cast<int>(kind)].add(r.outcome);
      if (kind != sim::ScenarioKind::Clear) between_by_shape[shape].add(r.outcome);
      timeout += r.outcome == sim::Outcome::Timeout;
      wall += r.outcome == sim::Outcome::Collision && r.touched_wall;
      obstacle += r.outcome == sim::Outcome::Collision && r.touched_obstacle;
      steps += r.steps;
      ratio += r.path_length / r.shortest;
      if (args.has("verbose")) {
        std::cout << nlohmann::json{{"scenario", i}, {"kind", sim::scenarioKindName(kind)}, {"shape", shape}, {"outcome", sim::outcomeName(r.outcome)}, {"steps", r.steps},
                                    {"decisions", r.decisions}, {"path_ratio", r.path_length / r.shortest}}.dump() << "\n";
      }
    }
    const double n = static_cast<double>(scenarios.size());
    nlohmann::json j{{"scenarios", scenarios.size()}, {"controller", kind}, {"temperature", temperature},
                     {"success_rate", success / n}, {"collision_rate", collision / n}, {"timeout_rate", timeout / n},
                     {"wall_collision_rate", wall / n}, {"obstacle_collision_rate", obstacle / n},
                     {"mean_steps", steps / n}, {"mean_path_ratio", ratio / n}};
    for (int k = 0; k < sim::kNumScenarioKinds; ++k) j["by_kind"][sim::scenarioKindName(static_cast<sim::ScenarioKind>(k))] = by_kind[k].json();
    j["between_by_shape"] = nlohmann::json::object();
    for (const auto& kv : between_by_shape) j["between_by_shape"][kv.first] = kv.second.json();
    if (policy) j["policy"] = policy_dir;
    j["simulator"] = simulator;
    std::cout << j.dump() << "\n";
    return 0;
  });
}
