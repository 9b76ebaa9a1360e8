#include "yamabico_rl/sonar/kohonen_map.h"

#include "som_kernels.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace yamabico_rl {
namespace sonar {

namespace {

// Squared distances of x to every node are accumulated in a buffer on the stack for maps up to
// this size (the default map has 96 nodes), on the heap beyond.
constexpr int kStackNodes = 1024;

// Neighbourhood factors below this are treated as 0: they change no weight visibly and would
// otherwise drift into denormal numbers, which are very slow on x86.
constexpr double kNegligible = 1e-100;

// Weight of the padding nodes: its squared distance to any input in [0, 1] is huge but finite.
constexpr double kPadding = 1e100;

class Scratch {
 public:
  explicit Scratch(int n) {
    if (n > kStackNodes) heap_.resize(static_cast<std::size_t>(n));
    data_ = n > kStackNodes ? heap_.data() : stack_;
  }
  double* data() { return data_; }

 private:
  double stack_[kStackNodes];
  std::vector<double> heap_;
  double* data_;
};

}  // namespace

KohonenMap::KohonenMap(int cols, int rows, Topology topology, int inputs, double max_range)
    : cols_(cols), rows_(rows), topology_(topology), inputs_(inputs), max_range_(max_range) {
  if (cols < 1 || rows < 1 || static_cast<long long>(cols) * rows > 1000000)
    throw std::invalid_argument("Kohonen map: grid " + std::to_string(cols) + "x" + std::to_string(rows) +
                                " is not a valid size (1..1000000 nodes)");
  if (inputs < 1 || inputs > 1000)
    throw std::invalid_argument("Kohonen map: " + std::to_string(inputs) + " inputs is not in 1..1000");
  if (!(max_range > 0.0) || !std::isfinite(max_range))
    throw std::invalid_argument("Kohonen map: max_range " + std::to_string(max_range) + " must be > 0");
  padded_ = (nodeCount() + kBlock - 1) / kBlock * kBlock;
  w_ = Eigen::MatrixXd::Zero(padded_, inputs_);
  w_.bottomRows(padded_ - nodeCount()).setConstant(kPadding);
  buildLattice();
}

KohonenMap::KohonenMap(const GridConfig& grid)
    : KohonenMap(grid.cols, grid.rows, parseTopology(grid.topology), kFrontSonars, grid.max_range) {}

void KohonenMap::buildLattice() {
  const int n = nodeCount();
  ux_.resize(static_cast<std::size_t>(n));
  uy_.resize(static_cast<std::size_t>(n));
  const bool hex = topology_ == Topology::kHexagonal;
  step_x_ = hex ? 0.5 : 1.0;
  step_y_ = hex ? std::sqrt(3.0) / 2.0 : 1.0;
  for (int i = 0; i < n; ++i) {
    ux_[i] = hex ? 2 * col(i) + (row(i) & 1) : col(i);
    uy_[i] = row(i);
  }
  max_ux_ = *std::max_element(ux_.begin(), ux_.end());
  max_uy_ = *std::max_element(uy_.begin(), uy_.end());
  hx_.assign(static_cast<std::size_t>(max_ux_) + 1, 0.0);
  hy_.assign(static_cast<std::size_t>(max_uy_) + 1, 0.0);
  hrow_even_ = Eigen::ArrayXd::Zero(cols_);
  hrow_odd_ = Eigen::ArrayXd::Zero(cols_);
  g_ = Eigen::ArrayXd::Zero(padded_);  // the padding entries stay 0: padding nodes never move
}

Eigen::Vector2d KohonenMap::position(int node) const {
  return Eigen::Vector2d(ux_.at(node) * step_x_, uy_.at(node) * step_y_);
}

bool KohonenMap::adjacent(int a, int b) const {
  if (a == b) return false;
  return std::abs((position(a) - position(b)).norm() - 1.0) < 1e-9;
}

Eigen::MatrixXd KohonenMap::weights() const { return w_.topRows(nodeCount()); }

Eigen::VectorXd KohonenMap::weight(int node) const { return w_.row(node).transpose(); }

void KohonenMap::setWeights(const Eigen::MatrixXd& w) {
  if (w.rows() != nodeCount() || w.cols() != inputs_)
    throw std::invalid_argument("Kohonen map: weights are " + std::to_string(w.rows()) + "x" +
                                std::to_string(w.cols()) + ", expected " + std::to_string(nodeCount()) + "x" +
                                std::to_string(inputs_));
  w_.topRows(nodeCount()) = w;
}

Eigen::VectorXd KohonenMap::normalise(const Eigen::VectorXd& ranges) const {
  Eigen::VectorXd x(ranges.size());
  for (Eigen::Index i = 0; i < ranges.size(); ++i) {
    const double d = ranges[i];
    x[i] = std::isnan(d) ? 0.0 : std::clamp(d, 0.0, max_range_) / max_range_;
  }
  return x;
}

SampleMatrix KohonenMap::normalise(const SampleMatrix& ranges) const {
  SampleMatrix x(ranges.rows(), ranges.cols());
  for (Eigen::Index r = 0; r < ranges.rows(); ++r)
    for (Eigen::Index c = 0; c < ranges.cols(); ++c) {
      const double d = ranges(r, c);
      x(r, c) = std::isnan(d) ? 0.0 : std::clamp(d, 0.0, max_range_) / max_range_;
    }
  return x;
}

Winner KohonenMap::winner(const double* x) const {
  Winner w;
  w.node = kernels::winner(w_.data(), w_.rows(), inputs_, padded_, x, &w.squared_distance);
  return w;
}

std::pair<Winner, Winner> KohonenMap::twoBest(const double* x) const {
  const int n = nodeCount();
  Scratch scratch(padded_);
  Eigen::Map<Eigen::ArrayXd> acc(scratch.data(), padded_);
  acc = (w_.col(0).array() - x[0]).square();
  for (int d = 1; d < inputs_; ++d) acc += (w_.col(d).array() - x[d]).square();
  Winner first, second;
  first.squared_distance = second.squared_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double v = acc[i];
    if (v < first.squared_distance) {
      second = first;
      first = Winner{i, v};
    } else if (v < second.squared_distance) {
      second = Winner{i, v};
    }
  }
  return {first, second};
}

void KohonenMap::update(const double* x, int win, double eta, double sigma) {
  if (win < 0 || win >= nodeCount()) throw std::out_of_range("Kohonen map: winner index out of range");
  // table[k] = exp(-(k step)^2 / (2 sigma^2)) by the recurrence q^(k^2) = q^((k-1)^2) q^(2k-1).
  auto table = [sigma](double step, std::vector<double>& out) {
    const double q = std::exp(-step * step / (2.0 * sigma * sigma));
    const double q2 = q * q;
    double value = 1.0, factor = q;
    out[0] = 1.0;
    for (std::size_t k = 1; k < out.size(); ++k) {
      value = value < kNegligible ? 0.0 : value * factor;
      factor = factor < kNegligible ? 0.0 : factor * q2;
      out[k] = value;
    }
  };
  table(step_x_, hx_);
  table(step_y_, hy_);
  // g(n) = h_x * h_y * eta, built row by row: every row of the lattice uses one of at most two
  // rows of h_x factors (hexagonal lattices shift odd rows by half a spacing).
  const int wx = ux_[win], wy = uy_[win];
  const bool hex = topology_ == Topology::kHexagonal;
  for (int parity = 0; parity < (hex ? 2 : 1); ++parity) {
    double* row_factors = parity ? hrow_odd_.data() : hrow_even_.data();
    for (int c = 0; c < cols_; ++c) row_factors[c] = hx_[std::abs((hex ? 2 * c + parity : c) - wx)];
  }
  for (int r = 0; r < rows_; ++r) {
    const Eigen::ArrayXd& factors = (hex && (r & 1)) ? hrow_odd_ : hrow_even_;
    g_.segment(static_cast<Eigen::Index>(r) * cols_, cols_) = factors * hy_[std::abs(r - wy)] * eta;
  }
  const double* g = g_.data();
  kernels::update(w_.data(), w_.rows(), inputs_, padded_, g, x);
}

double KohonenMap::quantizationError(const SampleMatrix& samples) const {
  if (samples.rows() == 0) return 0.0;
  if (samples.cols() != inputs_) throw std::invalid_argument("Kohonen map: samples have the wrong width");
  double sum = 0.0;
  for (Eigen::Index r = 0; r < samples.rows(); ++r) sum += std::sqrt(winner(samples.row(r).data()).squared_distance);
  return sum / static_cast<double>(samples.rows());
}

double KohonenMap::topographicError(const SampleMatrix& samples) const {
  if (samples.rows() == 0 || nodeCount() < 2) return 0.0;
  if (samples.cols() != inputs_) throw std::invalid_argument("Kohonen map: samples have the wrong width");
  std::size_t errors = 0;
  for (Eigen::Index r = 0; r < samples.rows(); ++r) {
    const auto best = twoBest(samples.row(r).data());
    if (!adjacent(best.first.node, best.second.node)) ++errors;
  }
  return static_cast<double>(errors) / static_cast<double>(samples.rows());
}

void KohonenMap::initRandom(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < nodeCount(); ++i)
    for (int d = 0; d < inputs_; ++d) w_(i, d) = static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void KohonenMap::initFromSamples(const SampleMatrix& samples, std::uint64_t seed) {
  if (samples.rows() == 0) throw std::invalid_argument("Kohonen map: no samples to initialise from");
  if (samples.cols() != inputs_) throw std::invalid_argument("Kohonen map: samples have the wrong width");
  std::mt19937_64 rng(seed);
  const auto count = static_cast<std::uint64_t>(samples.rows());
  for (int i = 0; i < nodeCount(); ++i) w_.row(i) = samples.row(static_cast<Eigen::Index>(rng() % count));
}

void KohonenMap::initLinear(const SampleMatrix& samples) {
  if (samples.rows() < 2) throw std::invalid_argument("Kohonen map: linear init needs at least 2 samples");
  if (samples.cols() != inputs_) throw std::invalid_argument("Kohonen map: samples have the wrong width");
  const Eigen::RowVectorXd mean = samples.colwise().mean();
  const Eigen::MatrixXd centred = samples.rowwise() - mean;
  const Eigen::MatrixXd cov = centred.transpose() * centred / static_cast<double>(samples.rows() - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::Index last = inputs_ - 1;
  const Eigen::VectorXd pc1 = eig.eigenvectors().col(last) * std::sqrt(std::max(0.0, eig.eigenvalues()[last]));
  const Eigen::VectorXd pc2 = inputs_ > 1 ? Eigen::VectorXd(eig.eigenvectors().col(last - 1) *
                                                            std::sqrt(std::max(0.0, eig.eigenvalues()[last - 1])))
                                          : Eigen::VectorXd::Zero(inputs_);
  // The first component spans the longer lattice axis.
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  for (int i = 0; i < nodeCount(); ++i) {
    const Eigen::Vector2d p = position(i);
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  const bool x_longer = (max_x - min_x) >= (max_y - min_y);
  auto unit = [](double v, double lo, double hi) { return hi > lo ? 2.0 * (v - lo) / (hi - lo) - 1.0 : 0.0; };
  for (int i = 0; i < nodeCount(); ++i) {
    const Eigen::Vector2d p = position(i);
    const double a = unit(p.x(), min_x, max_x), b = unit(p.y(), min_y, max_y);
    w_.row(i) = mean + (x_longer ? a * pc1 + b * pc2 : b * pc1 + a * pc2).transpose();
  }
}

const char* KohonenMap::instructionSet() { return kernels::isa(); }

bool KohonenMap::operator==(const KohonenMap& o) const {
  return cols_ == o.cols_ && rows_ == o.rows_ && topology_ == o.topology_ && inputs_ == o.inputs_ &&
         max_range_ == o.max_range_ && weights() == o.weights();
}

}  // namespace sonar
}  // namespace yamabico_rl
