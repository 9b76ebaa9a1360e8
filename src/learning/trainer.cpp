#include "yamabico_rl/learning/trainer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <future>
#include <memory>
#include <sstream>

#include "yamabico_rl/learning/table_policy.h"
#include "yamabico_rl/sim/explorer.h"
#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/som_training.h"

namespace yamabico_rl {
namespace learning {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/** Learning from Easy Missions: the start distance and heading spread of the current level. */
class Curriculum {
 public:
  Curriculum(const TrainConfig& t, const sim::SimConfig& s) : t_(t), s_(s) {}
  bool full() const { return !t_.lem || distance() > s_.scenarios.max_target_distance; }
  int level() const { return level_; }
  double distance() const { return t_.lem_start_distance + level_ * t_.lem_distance_step; }
  /** 0 at the first level, 1 at the full task. */
  double progress() const {
    const double span = std::max(1e-9, s_.scenarios.max_target_distance - t_.lem_start_distance);
    return std::max(0.0, std::min(1.0, (distance() - t_.lem_start_distance) / span));
  }
  double headingSpread() const {
    return sim::deg2rad(t_.lem_start_heading_deg + progress() * (180.0 - t_.lem_start_heading_deg));
  }
  /** Obstacles in the way come in gradually: none at the first level, the full share at the full task. */
  double betweenShare() const { return s_.scenarios.between_share * progress(); }
  sim::Scenario scenario(sim::ScenarioGenerator& gen) const {
    return full() ? gen.next() : gen.nextAtDistance(distance(), headingSpread(), betweenShare());
  }
  /** Records an easy-mission outcome; moves to the next level when the level's window is good enough. */
  void record(sim::Outcome outcome) {
    if (full()) return;
    CurvePoint p;
    p.outcome = static_cast<int>(outcome);
    window_.add(p, true);
    if (window_.reached()) {
      ++level_;
      window_ = EpisodeLog(t_.lem_window, t_.lem_advance_rate);
    }
  }

 private:
  const TrainConfig& t_;
  const sim::SimConfig& s_;
  int level_ = 0;
  EpisodeLog window_{t_.lem_window, t_.lem_advance_rate};  //!< the current level's episodes
};

/** A thread's own simulator and perception (the table is shared, read-only while a batch runs). */
struct Worker {
  Worker(const sim::SimConfig& sim, const Perception& p) : world(sim), perception(p) {}
  sim::World world;
  Perception perception;
};

/** What one episode of a batch leaves for the update (whichever thread ran it). */
struct EpisodeSlot {
  std::vector<Transition> transitions;
  EpisodeResult result;
  double temperature_sum = 0.0;  //!< sum over the episode's decisions of the state temperature
};

}  // namespace

sonar::SampleMatrix exploreFarZone(const sim::SimConfig& sim_config, const sonar::QuantizerConfig& quantizer,
                                   const sonar::KohonenMap& shape, long long steps, uint64_t seed, long long* near) {
  sim::SimConfig c = sim_config;
  c.seed = static_cast<int64_t>(seed);
  sim::World world(c);
  sim::ScenarioGenerator scenarios(c, streamSeed(seed, 0, kStreamExplorationScenarios));
  sim::RandomExplorer explorer(sim::ExplorerConfig(), streamSeed(seed, 0, kStreamExplorationCommands));
  world.reset(scenarios.next());
  std::vector<double> ranges;
  sonar::SampleMatrix raw(steps, sonar::kFrontSonars);
  for (long long s = 0; s < steps; ++s) {
    const sim::StepResult r = world.step(explorer.next());
    world.sonarRanges(ranges);
    for (int i = 0; i < sonar::kFrontSonars; ++i) raw(s, i) = ranges[static_cast<size_t>(quantizer.first_sonar + i)];
    if (r.outcome != sim::Outcome::None) {
      world.reset(scenarios.next());
      explorer.restart();
    }
  }
  sonar::FarZoneSamples far = sonar::selectFarZone(raw, quantizer.near_threshold, shape.maxRange());
  if (near) *near = static_cast<long long>(far.near);
  return far.normalised;
}

void learn(const TrainSetup& setup, const Perception& prototype, Policy& policy, EpisodeLog& log,
           TrainSummary& summary, const std::function<void(const std::string&)>& progress, const volatile bool* stop) {
  const TrainConfig& t = setup.train;
  t.learn.check();
  policy.configure(t.learn);
  policy.checkFits(prototype.space());
  const int batch = t.batchSize();
  const int threads = std::min(t.workers, batch);
  std::vector<std::unique_ptr<Worker>> workers;
  for (int i = 0; i < threads; ++i) workers.push_back(std::make_unique<Worker>(setup.sim, prototype));
  std::vector<EpisodeSlot> slots(static_cast<size_t>(batch));

  Curriculum curriculum(t, setup.sim);
  const auto t0 = Clock::now();
  auto last_progress = t0;
  long long episode = 0;
  long long steps = 0;
  double last_temperature = 0.0;
  // A batch acts on a frozen policy (its table, its counts and one episode index for its schedules).
  auto runOne = [&](Worker& w, EpisodeSlot& slot, long long ep, long long batch_start, const sim::Scenario& sc,
                    bool online) {
    std::mt19937_64 rng(streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(ep), kStreamActions));
    ActingMode mode;
    mode.explore = true;
    mode.episode = batch_start;
    const std::unique_ptr<Controller> controller = policy.controller(mode);
    slot.transitions.clear();
    slot.temperature_sum = 0.0;
    // In a batch any thread may run any episode: its sensor noise must come from the episode, not from
    // what the thread's world ran before. (A batch of 1 keeps one world's stream, as the sim node does.)
    if (!online) w.world.seedNoise(streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(ep), kStreamBatchNoise));
    slot.result = runEpisode(w.world, w.perception, sc, *controller, rng, t.learn, [&](const Transition& tr) {
      slot.temperature_sum += controller->exploration();
      if (online) policy.learn(tr);
      slot.transitions.push_back(tr);
    });
    if (online) policy.endEpisode(slot.transitions);
  };

  bool done = false;
  while (!done) {
    // The last batch is cut short so that exactly max_episodes run.
    const int n = static_cast<int>(std::min<long long>(batch, std::max(1LL, t.max_episodes - episode)));
    const bool full = curriculum.full();
    std::vector<sim::Scenario> scenarios;
    std::vector<double> distances;
    for (int i = 0; i < n; ++i) {
      sim::ScenarioGenerator gen(setup.sim, streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(episode + i), kStreamScenario));
      scenarios.push_back(curriculum.scenario(gen));
      const sim::Scenario& s = scenarios.back();
      distances.push_back(std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y));
    }
    if (batch == 1) {
      runOne(*workers[0], slots[0], episode, episode, scenarios[0], true);
    } else {
      // The batch's episodes go to whichever thread is free (a shared counter), so a long episode does
      // not hold the others up; each one's outcome depends only on the frozen policy and its own seed.
      std::atomic<int> next{0};
      auto drain = [&](Worker& w) {
        for (int i = next++; i < n; i = next++) runOne(w, slots[i], episode + i, episode, scenarios[i], false);
      };
      std::vector<std::future<void>> jobs;
      for (size_t k = 1; k < workers.size(); ++k) jobs.push_back(std::async(std::launch::async, [&, k] { drain(*workers[k]); }));
      drain(*workers[0]);
      for (auto& j : jobs) j.get();
      for (int i = 0; i < n; ++i) {
        for (const Transition& tr : slots[i].transitions) policy.learn(tr);
        policy.endEpisode(slots[i].transitions);
      }
    }
    for (int i = 0; i < n; ++i) {
      const EpisodeResult& r = slots[i].result;
      steps += r.steps;
      if (!full) curriculum.record(r.outcome);
      CurvePoint p;
      p.episode = episode;
      p.full_task = full;
      p.start_distance = distances[i];
      p.outcome = static_cast<int>(r.outcome);
      p.steps = r.steps;
      p.decisions = r.decisions;
      p.temperature = slots[i].temperature_sum / std::max(1, r.decisions);
      last_temperature = p.temperature;
      p.wall_s = since(t0);
      log.add(p, full);
      ++episode;
      if (log.reached()) done = true;
    }
    const double elapsed = since(t0);
    if (episode >= t.max_episodes || elapsed >= t.max_seconds || (stop && *stop)) done = true;
    if (progress && (done || std::chrono::duration<double>(Clock::now() - last_progress).count() >= t.progress_interval)) {
      last_progress = Clock::now();
      std::ostringstream os;
      os.setf(std::ios::fixed);
      os.precision(1);
      os << "train: episode " << episode << "  ";
      if (curriculum.full()) os << "full task";
      else os << "easy missions level " << curriculum.level() << " (start " << curriculum.distance() << " m)";
      os << "  success " << 100.0 * log.windowSuccess() << " % of last " << log.windowSize()
         << " full-task trials  " << std::lround(steps / std::max(elapsed, 1e-9)) << " steps/s  T ";
      os.precision(4);
      os << last_temperature << " (mean over the last episode's decisions)  " << std::setprecision(1) << elapsed << " s";
      const double rate = episode / std::max(elapsed, 1e-9);
      if (!done && rate > 0) {
        const double left = std::min(t.max_seconds - elapsed, (t.max_episodes - episode) / rate);
        os << "  (at most " << std::setprecision(0) << std::max(0.0, left) << " s left)";
      }
      progress(os.str());
    }
  }
  summary.episodes += episode;
  summary.full_task_episodes += log.counted();
  summary.steps += steps;
  summary.success_rate = log.windowSuccess();
  summary.best_success_rate = log.bestSuccess();
  summary.best_episode = log.bestEpisode();
  summary.best_wall_s = log.bestWall();
  summary.reached = log.reached();
  summary.learning_s = since(t0);
  summary.steps_per_s = steps / std::max(summary.learning_s, 1e-9);
}

void learn(const TrainSetup& setup, const sonar::KohonenMap& map, QTable& q, std::vector<CurvePoint>& curve,
           TrainSummary& summary, const std::function<void(const std::string&)>& progress, const volatile bool* stop) {
  const Perception prototype(setup.tracker, sonar::SonarQuantizer(map, setup.quantizer));
  if (q.states() != prototype.space().size() || q.actions() != kNumActions) {
    throw std::invalid_argument("the Q table does not fit the state space (" + std::to_string(prototype.space().size()) + " x 9)");
  }
  TablePolicy policy(std::move(q), map, setup.train.learn);
  EpisodeLog log(setup.train.window, setup.train.target_success);
  learn(setup, prototype, policy, log, summary, progress, stop);
  q = policy.table();
  curve.insert(curve.end(), log.curve().begin(), log.curve().end());
}

TrainResult train(const TrainSetup& setup_in, const std::function<void(const std::string&)>& progress,
                  const volatile bool* stop) {
  TrainSetup setup = setup_in;
  const uint64_t seed = static_cast<uint64_t>(setup.train.seed);
  setup.sim.seed = setup.train.seed;  // one seed for everything
  setup.som.train.seed = setup.train.seed;
  const auto t0 = Clock::now();

  sonar::KohonenMap map(setup.som.grid);
  long long near = 0;
  if (progress) progress("train: exploring for " + std::to_string(setup.train.exploration_steps) + " control periods");
  const sonar::SampleMatrix far = exploreFarZone(setup.sim, setup.quantizer, map, setup.train.exploration_steps, seed, &near);
  TrainSummary summary;
  summary.exploration_steps = setup.train.exploration_steps;
  summary.exploration_s = since(t0);
  if (far.rows() < map.nodeCount()) {
    throw std::runtime_error("exploration found only " + std::to_string(far.rows()) +
                             " far-zone samples; raise exploration_steps");
  }
  if (progress) progress("train: training the " + std::to_string(map.nodeCount()) + "-node Kohonen map on " + std::to_string(far.rows()) + " far-zone samples");
  const auto t1 = Clock::now();
  const sonar::TrainResult som = sonar::trainOnline(map, far, setup.som.train);
  summary.som_s = since(t1);
  summary.som_quantization_error = som.quantization_error;
  summary.som_topographic_error = som.topographic_error;

  const Perception prototype(setup.tracker, sonar::SonarQuantizer(map, setup.quantizer));
  TrainResult result{map, nullptr, EpisodeLog(setup.train.window, setup.train.target_success), summary};
  result.policy = std::make_unique<TablePolicy>(
      QTable(prototype.space().size(), kNumActions, setup.train.learn.initial_q), map, setup.train.learn);
  learn(setup, prototype, *result.policy, result.log, result.summary, progress, stop);
  result.summary.wall_s = since(t0);
  return result;
}

}  // namespace learning
}  // namespace yamabico_rl
