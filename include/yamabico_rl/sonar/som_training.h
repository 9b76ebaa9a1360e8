#pragma once
/**
 * @file som_training.h
 * @brief Online (one sample at a time) training of a KohonenMap over a data set.
 */
#include <cstdint>
#include <functional>
#include <vector>

#include "yamabico_rl/sonar/kohonen_map.h"
#include "yamabico_rl/sonar/som_config.h"

namespace yamabico_rl {
namespace sonar {

/** @brief Quantization error after a number of updates. */
struct TrainCheckpoint {
  std::uint64_t updates = 0;
  double quantization_error = 0.0;
};

/** @brief What a training run did and how good the map came out. */
struct TrainResult {
  std::uint64_t samples = 0;         //!< training samples
  std::uint64_t updates = 0;         //!< single-sample weight updates (epochs * samples)
  double quantization_error = 0.0;   //!< on all training samples, after training
  double topographic_error = 0.0;    //!< on all training samples, after training
  double seconds = 0.0;              //!< [s] wall time of initialisation and updates (not evaluation)
  std::vector<TrainCheckpoint> history;  //!< quantization error before training and at checkpoints
};

/** @brief Called after each epoch with (epoch done, epochs); for progress output. */
using EpochCallback = std::function<void(int, int)>;

/**
 * @brief Initialises @p map as @p config.init says and trains it online: epochs passes over the
 * samples, each visiting every sample once (a new seeded random order per epoch when shuffle is
 * on), with the learning rate and radius following their schedules over all updates.
 * @param map      the map to train (its grid decides the lattice); its weights are replaced
 * @param samples  normalised training samples, one per row, map.inputs() columns
 * @throws std::invalid_argument when there are no samples or the widths differ
 */
TrainResult trainOnline(KohonenMap& map, const SampleMatrix& samples, const SomTrainConfig& config,
                        const EpochCallback& on_epoch = {});

/**
 * @brief The schedule alone, without initialisation: updates the map over the samples in exactly
 * the given order of row indices, for a comparison with another SOM implementation fed the same
 * order. The learning rate and radius follow the schedules of @p config over order.size() updates.
 */
void trainInOrder(KohonenMap& map, const SampleMatrix& samples, const std::vector<std::uint32_t>& order,
                  const SomTrainConfig& config);

/** @brief The radius a config starts at for a given map (radius_start, or max(cols, rows) / 2 when 0). */
double startRadius(const KohonenMap& map, const SomTrainConfig& config);

}  // namespace sonar
}  // namespace yamabico_rl
