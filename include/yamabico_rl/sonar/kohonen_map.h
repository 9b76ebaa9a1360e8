#pragma once
/**
 * @file kohonen_map.h
 * @brief A Kohonen self-organizing map over the 7 front sonar ranges (paper section 4.2.2 (A)).
 *
 * The map holds one weight vector per output node, in normalised input units: a range D [m] enters
 * as clamp(D, 0, max_range) / max_range, so every input and weight lies in [0, 1]. Node n sits at
 * column n % cols, row n / cols of a rectangular or hexagonal lattice (see Topology); training
 * (som_training.h) pulls the winner and its lattice neighbours towards each sample with a Gaussian
 * neighbourhood. No ROS, no I/O: see som_file.h for saving and loading.
 *
 * Not thread-safe for concurrent training; const methods (winner search, errors) may run
 * concurrently.
 */
#include <Eigen/Core>

#include <cstdint>
#include <utility>
#include <vector>

#include "yamabico_rl/sonar/som_config.h"

namespace yamabico_rl {
namespace sonar {

/** @brief Training or evaluation samples: one row per sample, in normalised units. */
using SampleMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/** @brief The winning node of a sample and its squared distance in normalised units. */
struct Winner {
  int node = -1;
  double squared_distance = 0.0;
};

/** @brief A rectangular or hexagonal Kohonen map with a Gaussian neighbourhood. */
class KohonenMap {
 public:
  /**
   * @brief An all-zero map.
   * @param cols, rows  lattice size (at least 1 each)
   * @param topology    lattice shape
   * @param inputs      length of an input vector (7 for the sonar quantizer)
   * @param max_range   [m] normalisation range (> 0)
   * @throws std::invalid_argument on a bad size or range
   */
  KohonenMap(int cols, int rows, Topology topology, int inputs, double max_range);
  /** @brief The map a GridConfig describes, with kFrontSonars inputs. */
  explicit KohonenMap(const GridConfig& grid);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int nodeCount() const { return cols_ * rows_; }
  int inputs() const { return inputs_; }
  Topology topology() const { return topology_; }
  double maxRange() const { return max_range_; }  //!< [m]

  /** @brief Column and row of a node. */
  int col(int node) const { return node % cols_; }
  int row(int node) const { return node / cols_; }
  /** @brief Position of a node on the lattice plane [node spacings] (used by the neighbourhood). */
  Eigen::Vector2d position(int node) const;
  /** @brief True when two distinct nodes are lattice neighbours (distance 1: 4 rect, 6 hex). */
  bool adjacent(int a, int b) const;

  /** @brief Weights, one row per node, normalised units. */
  Eigen::MatrixXd weights() const;
  /** @brief Weight vector of one node, normalised units. */
  Eigen::VectorXd weight(int node) const;
  /** @brief Replaces all weights (nodeCount() x inputs()); throws std::invalid_argument on a size mismatch. */
  void setWeights(const Eigen::MatrixXd& w);

  /** @brief clamp(D, 0, max_range) / max_range per element; NaN becomes 0 (callers filter invalid readings). */
  Eigen::VectorXd normalise(const Eigen::VectorXd& ranges) const;
  /** @brief The same for a matrix of ranges [m], one sample per row. */
  SampleMatrix normalise(const SampleMatrix& ranges) const;

  /** @brief Best matching node of a normalised sample (ties: the lowest index). x has inputs() values. */
  Winner winner(const double* x) const;
  Winner winner(const Eigen::VectorXd& x) const { return winner(x.data()); }
  /** @brief Best and second best node of a normalised sample. */
  std::pair<Winner, Winner> twoBest(const double* x) const;

  /**
   * @brief One online update: w_n += eta * h(n) * (x - w_n), h(n) = exp(-|p_n - p_win|^2 / (2 sigma^2)).
   * @param x      normalised sample (inputs() values)
   * @param win    winning node
   * @param eta    learning rate [-]
   * @param sigma  neighbourhood radius [node spacings] (> 0)
   */
  void update(const double* x, int win, double eta, double sigma);

  /** @brief Mean Euclidean distance between each normalised sample and its winner's weights. */
  double quantizationError(const SampleMatrix& samples) const;
  /** @brief Share of samples whose best and second-best nodes are not lattice neighbours. */
  double topographicError(const SampleMatrix& samples) const;

  /** @brief Uniform weights in [0, 1]^inputs, seeded. */
  void initRandom(std::uint64_t seed);
  /** @brief Each node a sample drawn (seeded) from the given normalised samples. */
  void initFromSamples(const SampleMatrix& samples, std::uint64_t seed);
  /**
   * @brief Kohonen's linear initialisation: the sample mean plus the plane of the two principal
   * components, spread over +-sqrt(eigenvalue) along the longer and the shorter lattice axis.
   */
  void initLinear(const SampleMatrix& samples);

  /** @brief The instruction set of the winner search and update kernels ("avx2" or "sse2"; same results). */
  static const char* instructionSet();

  /** @brief Bit-exact equality of shape, normalisation and weights. */
  bool operator==(const KohonenMap& o) const;
  bool operator!=(const KohonenMap& o) const { return !(*this == o); }

 private:
  void buildLattice();

  int cols_;
  int rows_;
  Topology topology_;
  int inputs_;
  double max_range_;
  // Weights, column-major (nodes rounded up to a multiple of kBlock) x inputs: one input dimension is
  // contiguous over all nodes, so the distances of a sample to a block of nodes stay in registers.
  // The padding rows sit far away from any input and are never updated, so they never win.
  static constexpr int kBlock = 8;  // = kernels::kBlock (src/sonar/som_kernels.h)
  int padded_ = 0;
  Eigen::MatrixXd w_;
  // The lattice positions of node n are (ux_[n] * step_x_, uy_[n] * step_y_) with integer ux, uy, so
  // a Gaussian neighbourhood factorises into two 1-D tables of exp(-(k step)^2 / (2 sigma^2)).
  std::vector<int> ux_;
  std::vector<int> uy_;
  double step_x_ = 1.0;
  double step_y_ = 1.0;
  int max_ux_ = 0;
  int max_uy_ = 0;
  // Work buffers of update() (which is not const anyway): the two neighbourhood tables and the
  // per-node factor eta * h(n), zero on the padding.
  std::vector<double> hx_;
  std::vector<double> hy_;
  Eigen::ArrayXd hrow_even_;
  Eigen::ArrayXd hrow_odd_;
  Eigen::ArrayXd g_;
};

}  // namespace sonar
}  // namespace yamabico_rl
