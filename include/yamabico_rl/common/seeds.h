#pragma once
/**
 * @file seeds.h
 * @brief Derived random seeds. Every random stream of a run comes from the one seed parameter
 * through streamSeed(seed, episode, stream), so the in-process trainer and the ROS graph draw the same
 * numbers for the same episode whatever runs in between (and parallel workers need no shared rng).
 *
 * Streams in use: 0 the episode's scenario, 1 the learner's action sampling, 2 evaluation sampling,
 * 3 the sensor noise of an episode run in a batch (the trainer's batch > 1), 10 and 11 exploration
 * scenarios and commands.
 */
#include <cstdint>

namespace yamabico_rl {

/** @brief A seed for stream `stream` of episode `episode` under base seed `seed` (splitmix64 mixing). */
inline uint64_t streamSeed(uint64_t seed, uint64_t episode, uint64_t stream) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ULL + episode * 0xBF58476D1CE4E5B9ULL + stream * 0x94D049BB133111EBULL + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr uint64_t kStreamScenario = 0;
constexpr uint64_t kStreamActions = 1;
constexpr uint64_t kStreamEvaluation = 2;
constexpr uint64_t kStreamBatchNoise = 3;
constexpr uint64_t kStreamExplorationScenarios = 10;
constexpr uint64_t kStreamExplorationCommands = 11;

}  // namespace yamabico_rl
