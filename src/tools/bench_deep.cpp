// yamabico_bench_deep: speed of the deep learner's parts: one action (the plain forward pass and
// libtorch's), one gradient step, one encoded observation, one simulated decision.
#include <time.h>

#include <chrono>
#include <fstream>
#include <random>

#include "deep_cli.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/deep_setup.h"
#include "yamabico_rl/learning/deep/dqn_learner.h"
#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl;
namespace deep = yamabico_rl::learning::deep;

static const char* kUsage =
    "usage: yamabico_bench_deep [--config DEEP_YAML] [--config-dir DIR] [--seconds S] [--torch-threads N]\n"
    "                           [--set KEY=VALUE]...\n"
    "  the network of the config (default config/deep.yaml): microseconds per action (plain C++ and\n"
    "  libtorch, one observation), milliseconds per gradient step (its batch), microseconds per encoded\n"
    "  observation and per simulated decision (render, track, read, encode). --torch-threads N (default 1)\n"
    "  sets libtorch's and OpenBLAS's threads; each figure runs about S seconds (default 2). Wall and\n"
    "  thread-CPU times both, as the machine may be shared.\n";

namespace {
double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
/** Runs f until `seconds` passed; returns wall and CPU seconds per call. */
template <class F>
nlohmann::json timeIt(double seconds, double unit, F f) {
  using clock = std::chrono::steady_clock;
  for (int i = 0; i < 10; ++i) f();
  long long n = 0;
  const auto t0 = clock::now();
  const double c0 = threadCpu();
  double wall = 0.0;
  do {
    for (int i = 0; i < 20; ++i) f();
    n += 20;
    wall = std::chrono::duration<double>(clock::now() - t0).count();
  } while (wall < seconds);
  const double cpu = threadCpu() - c0;
  return {{"wall", wall / n * unit}, {"cpu", cpu / n * unit}, {"calls", n}};
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> sets;
  std::vector<char*> rest = cli::takeSets(argc, argv, sets);
  return cli::run(kUsage, [&] {
    const cli::Args args(static_cast<int>(rest.size()), rest.data(), {"config", "config-dir", "seconds", "torch-threads"});
    const deep::DeepSetup setup = cli::loadDeepSetup(args, sets);
    const double seconds = args.number("seconds", 2.0);
    const int tt = static_cast<int>(args.integer("torch-threads", 1));
    deep::setTorchThreads(tt);

    deep::DeepEnv env(setup.sim, setup.tracker, setup.deep);
    const int dim = env.dim();
    deep::DqnLearner learner(setup.deep.network, setup.deep.dqn, dim, 1, setup.deep.train.learner_threads);
    deep::QFunction q(learner.params());
    const unsigned mask = setup.deep.dqn.actionMask();
    std::mt19937_64 rng(1);
    std::normal_distribution<float> nd(0.0f, 1.0f);
    std::vector<float> x(static_cast<size_t>(dim));
    for (float& v : x) v = nd(rng);
    volatile int sink = 0;
    nlohmann::json j;
    j["inputs"] = dim;
    j["parameters"] = learner.params().parameterCount();
    j["hidden"] = setup.deep.network.hidden;
    j["torch_threads"] = tt;
    j["learner_threads"] = setup.deep.train.learner_threads;
    j["action_plain_us"] = timeIt(seconds, 1e6, [&] { sink = sink + q.greedy(x.data(), mask); });
    j["action_torch_us"] = timeIt(seconds, 1e6, [&] { sink = sink + static_cast<int>(learner.values(x, 1)[0] > 0); });

    // a replay memory of random transitions, then gradient steps on it
    const deep::DqnConfig& dq = setup.deep.dqn;
    deep::ReplayBuffer replay(1, 20000, dim, dq.n_step, dq.decisionGamma());
    for (int i = 0; i < 5000; ++i) {
      for (float& v : x) v = nd(rng);
      replay.add(0, x.data(), static_cast<int>(rng() % 9), (rng() % 50) == 0 ? 1.0f : 0.0f,
                 (rng() % 80) == 0 ? deep::StepEnd::Terminal : deep::StepEnd::None);
    }
    deep::ReplayBatch batch;
    j["batch"] = dq.batch;
    j["sample_us"] = timeIt(seconds, 1e6, [&] { replay.sample(dq.batch, rng, 0.4, batch); });
    j["update_ms"] = timeIt(seconds, 1e3, [&] {
      replay.sample(dq.batch, rng, 0.4, batch);
      learner.update(batch);
    });

    // the simulator side: one decision of a robot turning in place, observed
    sim::ScenarioGenerator gen(setup.sim, streamSeed(1, 0, kStreamScenario));
    env.begin(gen.next());
    std::vector<float> out(static_cast<size_t>(dim));
    j["decision_us"] = timeIt(seconds, 1e6, [&] {
      if (env.step(6).outcome != sim::Outcome::None) env.begin(gen.next());
    });
    j["observe_us"] = timeIt(seconds, 1e6, [&] { env.perception().observe(env.world(), 6, out.data()); });
    std::ifstream la("/proc/loadavg");
    double load = 0;
    la >> load;
    j["load_average"] = load;
    std::cout << j.dump() << std::endl;
    return sink == 12345 ? 1 : 0;
  });
}
