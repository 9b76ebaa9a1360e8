// yamabico_bench_sim: decision steps per second of the core simulator on one core.
// A decision step is one control period: physics_steps_per_decision Box2D steps plus the 12-sonar
// reading, and, in the camera runs, one camera render at that resolution. The robot explores at
// random and a new random scenario starts whenever an episode ends, as in training.
#include <sched.h>

#include <chrono>

#include "cli.h"
#include "yamabico_rl/sim/explorer.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

using namespace yamabico_rl;

static const char* kUsage =
    "usage: yamabico bench sim [--seconds S] [--config SIM_YAML] [--config-dir DIR] [--profile P]\n"
    "  prints {no_camera_steps_per_s, camera_160x120_steps_per_s, camera_640x480_steps_per_s, ...}\n"
    YAMABICO_CONFIG_SET_USAGE;

namespace {

double stepsPerSecond(sim::SimConfig config, int width, int height, double seconds, long long& steps_done) {
  if (width > 0) {
    config.camera.width = width;
    config.camera.height = height;
  }
  sim::World world(config);
  sim::ScenarioGenerator scenarios(config, 7);
  sim::RandomExplorer explorer(sim::ExplorerConfig(), 7);
  world.reset(scenarios.next());
  std::vector<double> ranges;
  cv::Mat image;
  double checksum = 0;
  long long steps = 0;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int i = 0; i < 500; ++i) {
      const sim::StepResult r = world.step(explorer.next());
      world.sonarRanges(ranges);
      checksum += ranges[3];
      if (width > 0) {
        world.render(image);
        checksum += image.data[image.total() / 2];
      }
      if (r.outcome != sim::Outcome::None) world.reset(scenarios.next());
    }
    steps += 500;
    elapsed = std::chrono::duration<double>(clock::now() - t0).count();
  }
  if (checksum == -1) std::cerr << "";  // keep the work observable
  steps_done = steps;
  return steps / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"seconds", "config", "config-dir", "profile"});
    const double seconds = args.number("seconds", 2.0);
    if (!(seconds > 0 && seconds < 3600)) throw cli::UsageError("--seconds must be in (0, 3600)");
    const sim::SimConfig config = cli::loadSimConfig(args);
    cpu_set_t set;  // one core, as the benchmark promises
    CPU_ZERO(&set);
    CPU_SET(0, &set);
    sched_setaffinity(0, sizeof(set), &set);
    long long n0, n1, n2;
    std::cerr << "bench sim: no camera...\n";
    const double a = stepsPerSecond(config, 0, 0, seconds, n0);
    std::cerr << "bench sim: camera 160x120...\n";
    const double b = stepsPerSecond(config, 160, 120, seconds, n1);
    std::cerr << "bench sim: camera 640x480...\n";
    const double c = stepsPerSecond(config, 640, 480, seconds, n2);
    nlohmann::json j{{"no_camera_steps_per_s", std::lround(a)},
                     {"camera_160x120_steps_per_s", std::lround(b)},
                     {"camera_640x480_steps_per_s", std::lround(c)},
                     {"physics_steps_per_decision", config.physicsStepsPerControl()},
                     {"sonar_rays_per_decision", config.sonar.count * config.sonar.rays},
                     {"us_per_decision_no_camera", 1e6 / a},
                     {"steps_measured", n0 + n1 + n2}};
    std::cout << j.dump() << "\n";
    return 0;
  });
}
