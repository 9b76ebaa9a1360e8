#pragma once
/**
 * @file som_config.h
 * @brief Parameters of the Kohonen map (its grid) and of its training schedule. config/som.yaml
 * documents the same keys; tools read them from YAML through visit().
 */
#include <cstdint>
#include <string>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace sonar {

/** @brief Number of front sonars the quantizer uses (paper: sonars 0..6, -90 ... +90 deg). */
constexpr int kFrontSonars = 7;

/** @brief Lattice of the map's output nodes. */
enum class Topology {
  kRectangular,  //!< node (c, r) at (c, r); neighbours: the 4 units at lattice distance 1
  kHexagonal     //!< node (c, r) at (c + 0.5 * (r odd), r * sqrt(3)/2); neighbours: the 6 at distance 1
};

/** @brief "rectangular" / "hexagonal". */
const char* topologyName(Topology t);
/** @brief Parses "rectangular"/"rect" or "hexagonal"/"hex"; throws ParamError on anything else. */
Topology parseTopology(const std::string& name);

/** @brief The output layer of the map and the normalisation of its inputs. */
struct GridConfig {
  int cols = 12;                       //!< nodes per row (paper: 96 nodes in all)
  int rows = 8;                        //!< rows of nodes
  std::string topology = "rectangular"; //!< "rectangular" or "hexagonal"
  double max_range = 2.50;             //!< [m] readings are clamped to [0, max_range] and divided by it

  template <class V>
  void visit(V& v) {
    v("grid/cols", cols, 1, 1000, "nodes per row of the map");
    v("grid/rows", rows, 1, 1000, "rows of nodes of the map");
    v("grid/topology", topology, 0, 0, "'rectangular' or 'hexagonal'");
    v("grid/max_range", max_range, 0.01, 100.0, "[m] normalisation range of the inputs");
  }
  /** @brief Range checks and the topology name; throws ParamError. */
  void check();
};

/** @brief How a schedule value goes from its start to its end over the updates t = 0 .. T-1. */
enum class Decay {
  kExponential,  //!< v0 * (v1 / v0)^(t / T)
  kLinear,       //!< v0 + (v1 - v0) * t / T
  kAsymptotic    //!< v0 / (1 + 2 t / T), MiniSom's "asymptotic_decay" (ends at v0 / 3; v1 unused)
};
const char* decayName(Decay d);
/** @brief Parses "exponential", "linear", "asymptotic"; throws ParamError on anything else. */
Decay parseDecay(const std::string& name);
/** @brief Value of a schedule at update t of T. */
double scheduleValue(Decay decay, double start, double end, std::uint64_t t, std::uint64_t total);

/** @brief How the weights start before training. */
enum class Init {
  kLinear,   //!< mean + the plane of the two principal components (Kohonen's linear init; deterministic)
  kSamples,  //!< each node a random training sample (seeded)
  kRandom    //!< uniform in the unit cube of the normalised inputs (seeded)
};
const char* initName(Init i);
/** @brief Parses "linear", "samples", "random"; throws ParamError on anything else. */
Init parseInit(const std::string& name);

/** @brief Online training schedule (one weight update per training sample). */
struct SomTrainConfig {
  int epochs = 10;                       //!< passes over the far-zone samples (updates = epochs * samples)
  std::int64_t seed = 1;                 //!< seeds initialisation and the sample order
  std::string init = "linear";           //!< "linear", "samples" or "random"
  bool shuffle = true;                   //!< visit the samples in a new seeded random order each epoch
  double learning_rate_start = 0.5;      //!< [-] learning rate at the first update
  double learning_rate_end = 0.01;       //!< [-] learning rate at the last update
  std::string learning_rate_decay = "exponential"; //!< "exponential", "linear" or "asymptotic"
  double radius_start = 0.0;             //!< [node spacings] Gaussian sigma at the start; 0 = max(cols, rows) / 2
  double radius_end = 0.5;               //!< [node spacings] Gaussian sigma at the last update
  std::string radius_decay = "exponential"; //!< "exponential", "linear" or "asymptotic"
  int history_points = 10;               //!< quantization error evaluated this many times during training
  int history_samples = 2000;            //!< on at most this many samples (evenly spaced in the data)

  template <class V>
  void visit(V& v) {
    v("train/epochs", epochs, 1, 100000, "passes over the far-zone samples");
    v("train/seed", seed, 0, 9.0e15, "random seed (initialisation, sample order)");
    v("train/init", init, 0, 0, "'linear', 'samples' or 'random'");
    v("train/shuffle", shuffle, 0, 1, "new random sample order each epoch");
    v("train/learning_rate_start", learning_rate_start, 1e-6, 1.0, "[-] initial learning rate");
    v("train/learning_rate_end", learning_rate_end, 1e-6, 1.0, "[-] final learning rate");
    v("train/learning_rate_decay", learning_rate_decay, 0, 0, "'exponential', 'linear' or 'asymptotic'");
    v("train/radius_start", radius_start, 0.0, 1000.0, "[node spacings] initial sigma, 0 = half the grid");
    v("train/radius_end", radius_end, 1e-3, 1000.0, "[node spacings] final sigma");
    v("train/radius_decay", radius_decay, 0, 0, "'exponential', 'linear' or 'asymptotic'");
    v("train/history_points", history_points, 0, 10000, "quantization error checkpoints");
    v("train/history_samples", history_samples, 1, 100000000, "samples per checkpoint evaluation");
  }
  /** @brief Range checks and the names; throws ParamError. */
  void check();
};

/** @brief Everything config/som.yaml holds. */
struct SomConfig {
  GridConfig grid;
  SomTrainConfig train;

  template <class V>
  void visit(V& v) {
    grid.visit(v);
    train.visit(v);
  }
  void check() {
    grid.check();
    train.check();
  }
};

}  // namespace sonar
}  // namespace yamabico_rl
