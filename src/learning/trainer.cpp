#include "yamabico_rl/learning/trainer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <iomanip>
#include <future>
#include <memory>
#include <sstream>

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
  /** Records an easy-mission outcome; moves to the next level when the window is good enough. */
  void record(bool success) {
    if (full()) return;
    window_.push_back(success);
    successes_ += success;
    if (static_cast<int>(window_.size()) > t_.lem_window) {
      successes_ -= window_.front();
      window_.pop_front();
    }
    if (static_cast<int>(window_.size()) == t_.lem_window && successes_ > t_.lem_advance_rate * t_.lem_window) {
      ++level_;
      window_.clear();
      successes_ = 0;
    }
  }

 private:
  const TrainConfig& t_;
  const sim::SimConfig& s_;
  int level_ = 0;
  std::deque<bool> window_;
  int successes_ = 0;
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

void learn(const TrainSetup& setup, const sonar::KohonenMap& map, QTable& q, std::vector<CurvePoint>& curve,
           TrainSummary& summary, const std::function<void(const std::string&)>& progress, const volatile bool* stop) {
  const TrainConfig& t = setup.train;
  t.learn.check();
  const sonar::SonarQuantizer quantizer(map, setup.quantizer);
  const Perception prototype(setup.tracker, quantizer);
  if (q.states() != prototype.space().size() || q.actions() != kNumActions) {
    throw std::invalid_argument("the Q table does not fit the state space (" + std::to_string(prototype.space().size()) + " x 9)");
  }
  q.setAllowed(t.learn.actionMask());
  const int batch = t.batchSize();
  const int threads = std::min(t.workers, batch);
  std::vector<std::unique_ptr<Worker>> workers;
  for (int i = 0; i < threads; ++i) workers.push_back(std::make_unique<Worker>(setup.sim, prototype));
  std::vector<EpisodeSlot> slots(static_cast<size_t>(batch));

  Curriculum curriculum(t, setup.sim);
  std::deque<bool> window;
  int window_successes = 0;
  const auto t0 = Clock::now();
  auto last_progress = t0;
  long long episode = 0;
  long long steps = 0;
  double last_temperature = 0.0;
  // The table's updates and the counts the schedules read (frozen during a batch of more than one episode).
  QLearner learner(q, t.learn);
  auto runOne = [&](Worker& w, EpisodeSlot& slot, long long ep, const sim::Scenario& sc, double temperature, bool online) {
    std::mt19937_64 rng(streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(ep), kStreamActions));
    QController controller(q, t.learn.boltzmann, temperature);
    controller.setVisits(&learner.visits());
    slot.transitions.clear();
    slot.temperature_sum = 0.0;
    // In a batch any thread may run any episode: its sensor noise must come from the episode, not from
    // what the thread's world ran before. (A batch of 1 keeps one world's stream, as the sim node does.)
    if (!online) w.world.seedNoise(streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(ep), kStreamBatchNoise));
    slot.result = runEpisode(w.world, w.perception, sc, controller, rng, t.learn, [&](const Transition& tr) {
      slot.temperature_sum += controller.stateTemperature(tr.state);
      if (online) learner.update(tr);
      slot.transitions.push_back(tr);
    });
    if (online) learner.endEpisode(slot.transitions);
  };

  bool done = false;
  while (!done) {
    // The last batch is cut short so that exactly max_episodes run.
    const int n = static_cast<int>(std::min<long long>(batch, std::max(1LL, t.max_episodes - episode)));
    const bool full = curriculum.full();
    const double temperature = scheduledTemperature(t.learn.boltzmann, episode);
    std::vector<sim::Scenario> scenarios;
    std::vector<double> distances;
    for (int i = 0; i < n; ++i) {
      sim::ScenarioGenerator gen(setup.sim, streamSeed(static_cast<uint64_t>(t.seed), static_cast<uint64_t>(episode + i), kStreamScenario));
      scenarios.push_back(curriculum.scenario(gen));
      const sim::Scenario& s = scenarios.back();
      distances.push_back(std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y));
    }
    if (batch == 1) {
      runOne(*workers[0], slots[0], episode, scenarios[0], temperature, true);
    } else {
      // The batch's episodes go to whichever thread is free (a shared counter), so a long episode does
      // not hold the others up; each one's outcome depends only on the frozen table and its own seed.
      std::atomic<int> next{0};
      auto drain = [&](Worker& w) {
        for (int i = next++; i < n; i = next++) runOne(w, slots[i], episode + i, scenarios[i], temperature, false);
      };
      std::vector<std::future<void>> jobs;
      for (size_t k = 1; k < workers.size(); ++k) jobs.push_back(std::async(std::launch::async, [&, k] { drain(*workers[k]); }));
      drain(*workers[0]);
      for (auto& j : jobs) j.get();
      for (int i = 0; i < n; ++i) {
        for (const Transition& tr : slots[i].transitions) learner.update(tr);
        learner.endEpisode(slots[i].transitions);
      }
    }
    for (int i = 0; i < n; ++i) {
      const EpisodeResult& r = slots[i].result;
      const bool success = r.outcome == sim::Outcome::Success;
      steps += r.steps;
      if (full) {
        ++summary.full_task_episodes;
        window.push_back(success);
        window_successes += success;
        if (static_cast<int>(window.size()) > t.window) {
          window_successes -= window.front();
          window.pop_front();
        }
      } else {
        curriculum.record(success);
      }
      CurvePoint p;
      p.episode = episode;
      p.full_task = full;
      p.start_distance = distances[i];
      p.outcome = static_cast<int>(r.outcome);
      p.steps = r.steps;
      p.decisions = r.decisions;
      p.temperature = t.learn.boltzmann.perState() ? slots[i].temperature_sum / std::max(1, r.decisions) : temperature;
      last_temperature = p.temperature;
      p.window_success = window.empty() ? 0.0 : double(window_successes) / double(window.size());
      p.wall_s = since(t0);
      if (full && static_cast<int>(window.size()) == t.window && p.window_success > summary.best_success_rate) {
        summary.best_success_rate = p.window_success;
        summary.best_episode = episode;
        summary.best_wall_s = p.wall_s;
      }
      curve.push_back(p);
      ++episode;
      if (static_cast<int>(window.size()) == t.window && double(window_successes) / t.window > t.target_success) {
        summary.reached = true;
        done = true;
      }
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
      os << "  success " << 100.0 * (window.empty() ? 0.0 : double(window_successes) / window.size()) << " % of last "
         << window.size() << " full-task trials  " << std::lround(steps / std::max(elapsed, 1e-9)) << " steps/s  T ";
      os.precision(4);
      os << last_temperature << (t.learn.boltzmann.perState() ? " (mean over the last episode's states)" : "") << "  "
         << std::setprecision(1) << elapsed << " s";
      progress(os.str());
    }
  }
  summary.episodes += episode;
  summary.steps += steps;
  summary.success_rate = window.empty() ? 0.0 : double(window_successes) / double(window.size());
  summary.learning_s = since(t0);
  summary.steps_per_s = steps / std::max(summary.learning_s, 1e-9);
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

  const sonar::SonarQuantizer quantizer(map, setup.quantizer);
  TrainResult result{map, QTable(vision::kNumVisionStates * quantizer.stateCount(), kNumActions, setup.train.learn.initial_q), {}, summary};
  learn(setup, map, result.q, result.curve, result.summary, progress, stop);
  result.summary.wall_s = since(t0);
  return result;
}

}  // namespace learning
}  // namespace yamabico_rl
