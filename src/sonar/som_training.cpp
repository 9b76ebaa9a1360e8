#include "yamabico_rl/sonar/som_training.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>
#include <stdexcept>

namespace yamabico_rl {
namespace sonar {

namespace {

// Fisher-Yates with plain modulo draws: the same order for the same seed on every standard library.
void shuffle(std::vector<std::uint32_t>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng() % i]);
}

SampleMatrix evenlySpaced(const SampleMatrix& samples, int count) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index m = std::min<Eigen::Index>(n, std::max(1, count));
  SampleMatrix out(m, samples.cols());
  for (Eigen::Index i = 0; i < m; ++i) out.row(i) = samples.row(i * n / m);
  return out;
}

class Schedule {
 public:
  Schedule(const KohonenMap& map, const SomTrainConfig& config, std::uint64_t total)
      : lr_decay_(parseDecay(config.learning_rate_decay)),
        radius_decay_(parseDecay(config.radius_decay)),
        lr0_(config.learning_rate_start),
        lr1_(config.learning_rate_end),
        r0_(startRadius(map, config)),
        r1_(config.radius_end),
        total_(total) {}
  double eta(std::uint64_t t) const { return scheduleValue(lr_decay_, lr0_, lr1_, t, total_); }
  double sigma(std::uint64_t t) const { return scheduleValue(radius_decay_, r0_, r1_, t, total_); }

 private:
  Decay lr_decay_, radius_decay_;
  double lr0_, lr1_, r0_, r1_;
  std::uint64_t total_;
};

}  // namespace

double startRadius(const KohonenMap& map, const SomTrainConfig& config) {
  return config.radius_start > 0.0 ? config.radius_start : std::max(map.cols(), map.rows()) / 2.0;
}

TrainResult trainOnline(KohonenMap& map, const SampleMatrix& samples, const SomTrainConfig& config,
                        const EpochCallback& on_epoch) {
  if (samples.rows() == 0) throw std::invalid_argument("SOM training: no training samples");
  if (samples.cols() != map.inputs())
    throw std::invalid_argument("SOM training: samples have " + std::to_string(samples.cols()) +
                                " columns, the map expects " + std::to_string(map.inputs()));
  if (samples.rows() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("SOM training: too many samples");

  TrainResult result;
  result.samples = static_cast<std::uint64_t>(samples.rows());
  const std::uint64_t total = result.samples * static_cast<std::uint64_t>(config.epochs);
  const Schedule schedule(map, config, total);
  const SampleMatrix probe = evenlySpaced(samples, config.history_samples);
  std::mt19937_64 rng(static_cast<std::uint64_t>(config.seed));

  const auto start = std::chrono::steady_clock::now();
  double eval_seconds = 0.0;
  auto checkpoint = [&](std::uint64_t updates) {
    const auto t0 = std::chrono::steady_clock::now();
    result.history.push_back({updates, map.quantizationError(probe)});
    eval_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  switch (parseInit(config.init)) {
    case Init::kLinear:
      if (samples.rows() >= 2) {
        map.initLinear(samples);
        break;
      }
      [[fallthrough]];
    case Init::kSamples:
      map.initFromSamples(samples, rng());
      break;
    case Init::kRandom:
      map.initRandom(rng());
      break;
  }
  const int points = config.history_points;
  if (points > 0) checkpoint(0);
  std::uint64_t next_point = points > 0 ? total / static_cast<std::uint64_t>(points) : total + 1;
  int point = 1;

  std::vector<std::uint32_t> order(static_cast<std::size_t>(samples.rows()));
  std::iota(order.begin(), order.end(), 0u);
  std::uint64_t t = 0;
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    if (config.shuffle) shuffle(order, rng);
    for (const std::uint32_t i : order) {
      const double* x = samples.row(i).data();
      map.update(x, map.winner(x).node, schedule.eta(t), schedule.sigma(t));
      ++t;
      if (t == next_point) {
        checkpoint(t);
        ++point;
        next_point = point <= points ? total * static_cast<std::uint64_t>(point) / static_cast<std::uint64_t>(points)
                                     : total + 1;
      }
    }
    if (on_epoch) on_epoch(epoch + 1, config.epochs);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - eval_seconds;
  result.updates = t;
  result.quantization_error = map.quantizationError(samples);
  result.topographic_error = map.topographicError(samples);
  return result;
}

void trainInOrder(KohonenMap& map, const SampleMatrix& samples, const std::vector<std::uint32_t>& order,
                  const SomTrainConfig& config) {
  if (samples.cols() != map.inputs()) throw std::invalid_argument("SOM training: samples have the wrong width");
  const Schedule schedule(map, config, order.size());
  std::uint64_t t = 0;
  for (const std::uint32_t i : order) {
    if (i >= samples.rows()) throw std::out_of_range("SOM training: sample index out of range");
    const double* x = samples.row(i).data();
    map.update(x, map.winner(x).node, schedule.eta(t), schedule.sigma(t));
    ++t;
  }
}

}  // namespace sonar
}  // namespace yamabico_rl
