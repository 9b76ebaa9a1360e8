#include "yamabico_rl/learning/deep/deep_trainer.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/learning/deep/deep_env.h"
#include "yamabico_rl/learning/deep/dqn_learner.h"
#include "yamabico_rl/learning/deep/replay.h"
#include "yamabico_rl/learning/state_space.h"
#include "yamabico_rl/sim/scenario.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

double explorationAt(const DqnConfig& c, long long decisions) {
  if (c.eps_decay <= 0 || decisions >= c.eps_decay) return c.eps_end;
  const double f = static_cast<double>(decisions) / static_cast<double>(c.eps_decay);
  return c.eps_start + f * (c.eps_end - c.eps_start);
}

std::string curveCsv(const std::vector<DeepCurvePoint>& curve) {
  std::ostringstream csv;
  csv << "episode,full_task,start_distance,outcome,steps,decisions,temperature,window_success,wall_s,total_decisions,loss\n";
  for (const DeepCurvePoint& p : curve) {
    csv << p.episode << ",1," << std::setprecision(4) << p.start_distance << "," << p.outcome << "," << p.steps << ","
        << p.decisions << "," << p.epsilon << "," << p.window_success << "," << std::setprecision(6) << p.wall_s << ","
        << p.total_decisions << "," << std::setprecision(4) << p.loss << "\n";
  }
  return csv.str();
}

namespace {
/** The seeds.h stream of the replay memory's sampling. */
constexpr uint64_t kStreamReplay = 20;
/** The stream of the check scenarios. */
constexpr uint64_t kStreamCheck = 21;

double threadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double processCpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double loadAverage() {
  std::ifstream in("/proc/loadavg");
  double l = 0.0;
  in >> l;
  return l;
}

/** Runs work(t) on threads t = 0..n-1 once per round(). */
class Pool {
 public:
  Pool(int n, std::function<void(int)> work) : work_(std::move(work)) {
    for (int t = 0; t < n; ++t) threads_.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> l(m_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void start() {
    {
      std::lock_guard<std::mutex> l(m_);
      ++round_;
      busy_ = static_cast<int>(threads_.size());
    }
    cv_.notify_all();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m_);
    done_cv_.wait(l, [this] { return busy_ == 0; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void loop(int t) {
    long long seen = 0;
    while (true) {
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [&] { return quit_ || round_ != seen; });
        if (quit_) return;
        seen = round_;
      }
      try {
        work_(t);
      } catch (...) {
        std::lock_guard<std::mutex> l(m_);
        if (!error_) error_ = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> l(m_);
        --busy_;
      }
      done_cv_.notify_all();
    }
  }
  std::function<void(int)> work_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  long long round_ = 0;
  int busy_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

struct Record {
  int action;
  float reward;
  StepEnd end;
  int periods;
};

/** One environment and what it collected in the current round. */
struct Slot {
  std::unique_ptr<DeepEnv> env;
  std::unique_ptr<sim::ScenarioGenerator> gen;
  std::mt19937_64 rng;
  long long episodes = 0;  // started
  bool running = false;
  double start_distance = 0.0;
  std::vector<float> obs;    // round_decisions x dim: the observation of each decision
  std::vector<float> finals; // final observations of truncated episodes, in order
  std::vector<Record> recs;
  std::vector<DeepCurvePoint> finished;
};
}  // namespace

DeepTrainResult trainDeep(const DeepSetup& setup, const std::function<void(const std::string&)>& progress,
                          const volatile bool* stop, const MlpParams* init) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double cpu0 = processCpu();
  const auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
  DeepConfig cfg = setup.deep;
  cfg.check();
  const DqnConfig& dq = cfg.dqn;
  const DeepTrainConfig& tc = cfg.train;
  const uint64_t seed = static_cast<uint64_t>(tc.seed);
  setTorchThreads(1);

  sim::SimConfig train_sim = setup.sim;
  if (tc.between_share >= 0.0) train_sim.scenarios.between_share = tc.between_share;
  const int envs = tc.envs;
  std::vector<Slot> slots(static_cast<size_t>(envs));
  for (Slot& s : slots) s.env = std::make_unique<DeepEnv>(setup.sim, setup.tracker, cfg);
  const int dim = slots[0].env->dim();
  const unsigned mask = dq.actionMask();
  std::vector<int> allowed;
  for (int a = 0; a < kNumActions; ++a) {
    if (mask & (1u << a)) allowed.push_back(a);
  }

  DqnLearner learner(cfg.network, dq, dim, seed, tc.learner_threads);
  if (init) learner.setParams(*init);
  ReplayBuffer replay(envs, dq.replay_capacity, dim, dq.n_step, dq.decisionGamma(), dq.prioritized ? dq.per_alpha : 0.0,
                      dq.per_eps);
  std::mt19937_64 replay_rng(streamSeed(seed, 0, kStreamReplay));

  MlpParams snapshot = learner.params();
  double round_eps = explorationAt(dq, 0);
  const int rd = tc.round_decisions;

  // One round of one environment: rd decisions with the snapshot's network.
  auto collect = [&](Slot& s, int e, QFunction& q) {
    s.obs.resize(static_cast<size_t>(rd) * static_cast<size_t>(dim));
    s.finals.clear();
    s.recs.clear();
    s.finished.clear();
    std::vector<float> qv(kNumActions);
    for (int i = 0; i < rd; ++i) {
      if (!s.running) {
        const long long g = s.episodes * envs + e;
        s.gen = std::make_unique<sim::ScenarioGenerator>(train_sim, streamSeed(seed, static_cast<uint64_t>(g), kStreamScenario));
        const sim::Scenario sc = s.gen->next();
        s.rng.seed(streamSeed(seed, static_cast<uint64_t>(g), kStreamActions));
        s.env->world().seedNoise(streamSeed(seed, static_cast<uint64_t>(g), kStreamBatchNoise));
        s.env->begin(sc);
        s.start_distance = std::hypot(sc.target_x - sc.robot.x, sc.target_y - sc.robot.y);
        ++s.episodes;
        s.running = true;
      }
      const float* o = s.env->obs().data();
      std::copy(o, o + dim, s.obs.begin() + static_cast<long>(i) * dim);
      int a;
      if (dq.exploration == "epsilon") {
        if (std::uniform_real_distribution<double>(0.0, 1.0)(s.rng) < round_eps) {
          a = allowed[std::uniform_int_distribution<size_t>(0, allowed.size() - 1)(s.rng)];
        } else {
          a = q.greedy(o, mask);
        }
      } else {
        q.values(o, qv.data());
        const double t = std::max(1e-6, round_eps);
        double mx = -1e300;
        for (int k : allowed) mx = std::max(mx, static_cast<double>(qv[static_cast<size_t>(k)]));
        double w[kNumActions], sum = 0.0;
        for (size_t j = 0; j < allowed.size(); ++j) sum += (w[j] = std::exp((qv[static_cast<size_t>(allowed[j])] - mx) / t));
        double u = std::uniform_real_distribution<double>(0.0, sum)(s.rng);
        a = allowed.back();
        for (size_t j = 0; j < allowed.size(); ++j) {
          if ((u -= w[j]) < 0.0) {
            a = allowed[j];
            break;
          }
        }
      }
      const DecisionResult d = s.env->step(a);
      s.recs.push_back({a, d.reward, d.end, d.periods});
      if (d.end == StepEnd::Truncated) s.finals.insert(s.finals.end(), s.env->obs().begin(), s.env->obs().end());
      if (d.outcome != sim::Outcome::None) {
        const EpisodeResult& r = s.env->result();
        DeepCurvePoint p;
        p.start_distance = s.start_distance;
        p.outcome = static_cast<int>(r.outcome);
        p.steps = r.steps;
        p.decisions = r.decisions;
        p.epsilon = round_eps;
        s.finished.push_back(p);
        s.running = false;
      }
    }
  };

  const int threads = tc.threads;
  const int nt = std::max(1, threads);
  // the check scenarios: the same ones at every check
  std::vector<sim::Scenario> check_set;
  if (tc.check_every > 0) {
    sim::SimConfig check_sim = train_sim;
    if (tc.check_between_share >= 0.0) check_sim.scenarios.between_share = tc.check_between_share;
    for (int i = 0; i < tc.check_episodes; ++i) {
      sim::ScenarioGenerator gen(check_sim, streamSeed(seed, static_cast<uint64_t>(i), kStreamCheck));
      check_set.push_back(gen.next());
    }
  }
  std::vector<std::unique_ptr<DeepEnv>> check_envs(static_cast<size_t>(nt));
  std::vector<long long> check_wins(static_cast<size_t>(nt), 0);
  bool check_due = false;
  auto check = [&](int t, QFunction& q) {
    auto& env = check_envs[static_cast<size_t>(t)];
    if (!env) env = std::make_unique<DeepEnv>(setup.sim, setup.tracker, cfg);
    long long wins = 0;
    for (size_t i = static_cast<size_t>(t); i < check_set.size(); i += static_cast<size_t>(nt)) {
      wins += runGreedyEpisode(*env, q, mask, check_set[i]).outcome == sim::Outcome::Success;
    }
    check_wins[static_cast<size_t>(t)] = wins;
  };
  std::vector<QFunction> qfs(static_cast<size_t>(nt));
  std::vector<double> collect_cpu(static_cast<size_t>(nt), 0.0);
  auto work = [&](int t) {
    const double c0 = threadCpu();
    qfs[static_cast<size_t>(t)].setParams(snapshot);
    for (int e = t; e < envs; e += nt) collect(slots[static_cast<size_t>(e)], e, qfs[static_cast<size_t>(t)]);
    if (check_due) check(t, qfs[static_cast<size_t>(t)]);
    collect_cpu[static_cast<size_t>(t)] += threadCpu() - c0;
  };
  auto checkRate = [&] {
    long long w = 0;
    for (long long x : check_wins) w += x;
    return static_cast<double>(w) / static_cast<double>(std::max<size_t>(1, check_set.size()));
  };
  MlpParams best;
  double best_check = -1.0;
  long long next_check = tc.check_every > 0 ? std::max(tc.check_from, tc.check_every) : -1;
  std::unique_ptr<Pool> pool;
  if (threads > 0) pool = std::make_unique<Pool>(threads, work);

  DeepTrainResult res;
  res.layout = slots[0].env->perception().layout();
  DeepTrainSummary& sum = res.summary;
  std::deque<int> window;
  int window_success = 0;
  long long decisions = 0;
  double last_progress = -1e9;
  double round_loss = 0.0;
  double learn_cpu = 0.0;
  ReplayBatch batch;
  std::vector<float> td;

  while (true) {
    if (decisions >= tc.max_decisions || (stop && *stop)) break;
    if (elapsed() >= tc.max_seconds) {
      sum.stopped_by_time = true;
      break;
    }
    round_eps = explorationAt(dq, decisions);
    long long want = 0;
    if (decisions >= dq.learning_starts && replay.sampleable() > 0) {
      want = static_cast<long long>(std::floor(static_cast<double>(decisions - dq.learning_starts) / dq.train_every)) + 1;
    }
    const long long todo = std::max(0LL, want - learner.updates());
    check_due = next_check >= 0 && decisions >= next_check;
    const long long snapshot_decisions = decisions;
    if (dq.lr_end >= 0.0) {
      const double f = std::min(1.0, static_cast<double>(decisions) / static_cast<double>(tc.max_decisions));
      learner.setLearningRate(dq.lr + f * (dq.lr_end - dq.lr));
    }
    if (pool) pool->start();
    else work(0);
    // the learner, beside the collectors, on the memory as it was at the end of the last round
    const double l0 = threadCpu();
    double loss_sum = 0.0;
    for (long long u = 0; u < todo; ++u) {
      const double beta = dq.per_beta + (1.0 - dq.per_beta) * std::min(1.0, static_cast<double>(decisions) / static_cast<double>(tc.max_decisions));
      replay.sample(dq.batch, replay_rng, beta, batch);
      const UpdateStats st = learner.update(batch, dq.prioritized ? &td : nullptr);
      if (dq.prioritized) replay.updatePriorities(batch.index, td);
      loss_sum += st.loss;
    }
    learn_cpu += threadCpu() - l0;
    if (todo > 0) round_loss = loss_sum / static_cast<double>(todo);
    if (pool) pool->wait();
    // the round's decisions enter the memory, environment by environment
    for (int e = 0; e < envs; ++e) {
      Slot& s = slots[static_cast<size_t>(e)];
      size_t fin = 0;
      for (size_t i = 0; i < s.recs.size(); ++i) {
        const Record& r = s.recs[i];
        const float* fo = nullptr;
        if (r.end == StepEnd::Truncated) {
          fo = s.finals.data() + fin * static_cast<size_t>(dim);
          ++fin;
        }
        replay.add(e, s.obs.data() + i * static_cast<size_t>(dim), r.action, r.reward, r.end, fo);
        sum.steps += r.periods;
      }
      decisions += static_cast<long long>(s.recs.size());
      for (DeepCurvePoint p : s.finished) {
        const bool ok = p.outcome == static_cast<int>(sim::Outcome::Success);
        window.push_back(ok);
        window_success += ok;
        if (static_cast<int>(window.size()) > tc.window) {
          window_success -= window.front();
          window.pop_front();
        }
        p.episode = sum.episodes++;
        p.window_success = static_cast<double>(window_success) / static_cast<double>(window.size());
        p.wall_s = elapsed();
        p.total_decisions = decisions;
        p.loss = round_loss;
        if (static_cast<int>(window.size()) == tc.window) sum.best_success_rate = std::max(sum.best_success_rate, p.window_success);
        res.curve.push_back(p);
      }
    }
    ++sum.rounds;
    if (check_due) {
      const double rate = checkRate();
      sum.checks.emplace_back(snapshot_decisions, rate);
      if (rate > best_check) {
        best_check = rate;
        best = snapshot;
        sum.kept_decisions = snapshot_decisions;
      }
      while (next_check <= decisions) next_check += tc.check_every;
      if (progress) {
        std::ostringstream os;
        os << std::fixed << std::setprecision(3) << "deep: check at " << snapshot_decisions << " decisions: greedy success "
           << rate << " (best " << best_check << " at " << sum.kept_decisions << ")";
        progress(os.str());
      }
    }
    snapshot = learner.params();
    const double now = elapsed();
    if (progress && now - last_progress >= tc.progress_interval) {
      last_progress = now;
      std::ostringstream os;
      os << std::fixed << std::setprecision(3) << "deep: episodes " << sum.episodes << "  decisions " << decisions << " ("
         << std::setprecision(0) << decisions / std::max(1e-9, now) << "/s)  updates " << learner.updates() << std::setprecision(3)
         << "  success " << (window.empty() ? 0.0 : static_cast<double>(window_success) / window.size()) << "  loss " << std::setprecision(5)
         << round_loss << std::setprecision(3) << "  " << (dq.exploration == "epsilon" ? "epsilon " : "temperature ") << round_eps
         << std::setprecision(0) << "  time left "
         << std::max(0.0, std::min(tc.max_seconds - now,
                                   (tc.max_decisions - decisions) * now / std::max<long long>(1, decisions)))
         << " s";
      progress(os.str());
    }
  }
  pool.reset();
  res.net = snapshot;
  if (tc.check_every > 0) {  // the last network competes too
    QFunction q(snapshot);
    for (int t = 0; t < nt; ++t) check(t, q);
    const double rate = checkRate();
    sum.checks.emplace_back(decisions, rate);
    if (rate > best_check) {
      best_check = rate;
      sum.kept_decisions = -1;
    } else {
      res.net = best;
    }
    sum.kept_check = best_check;
  }
  sum.decisions = decisions;
  sum.updates = learner.updates();
  sum.wall_s = elapsed();
  sum.cpu_s = processCpu() - cpu0;
  for (double c : collect_cpu) sum.collect_s += c;
  sum.learn_s = learn_cpu;
  sum.steps_per_s = static_cast<double>(sum.steps) / std::max(1e-9, sum.wall_s);
  sum.updates_per_s = static_cast<double>(sum.updates) / std::max(1e-9, sum.wall_s);
  sum.success_rate = window.empty() ? 0.0 : static_cast<double>(window_success) / static_cast<double>(window.size());
  sum.last_loss = round_loss;
  sum.final_epsilon = explorationAt(dq, decisions);
  sum.load_average = loadAverage();
  return res;
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
