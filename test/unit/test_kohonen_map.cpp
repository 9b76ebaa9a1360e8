// Kohonen map core: lattice, winner search, update rule, training on clustered data, quality figures.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "yamabico_rl/sonar/kohonen_map.h"
#include "yamabico_rl/sonar/som_training.h"

using namespace yamabico_rl::sonar;

namespace {

// Samples around a few well separated centres in the unit cube of 7 inputs.
SampleMatrix clusters(const std::vector<Eigen::VectorXd>& centres, int per_cluster, double spread,
                      std::vector<int>* labels, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, spread);
  SampleMatrix s(static_cast<Eigen::Index>(centres.size()) * per_cluster, kFrontSonars);
  Eigen::Index r = 0;
  for (int i = 0; i < per_cluster; ++i)
    for (std::size_t c = 0; c < centres.size(); ++c, ++r) {
      for (int d = 0; d < kFrontSonars; ++d) s(r, d) = centres[c][d] + noise(rng);
      if (labels) labels->push_back(static_cast<int>(c));
    }
  return s;
}

std::vector<Eigen::VectorXd> fourCentres() {
  std::vector<Eigen::VectorXd> c(4, Eigen::VectorXd::Constant(kFrontSonars, 0.5));
  c[0] << 0.1, 0.1, 0.1, 0.9, 0.9, 0.9, 0.9;  // wall on the right
  c[1] << 0.9, 0.9, 0.9, 0.9, 0.1, 0.1, 0.1;  // wall on the left
  c[2] << 0.9, 0.9, 0.2, 0.1, 0.2, 0.9, 0.9;  // something ahead
  c[3] << 0.9, 0.9, 0.9, 0.9, 0.9, 0.9, 0.9;  // open space
  return c;
}

Eigen::VectorXd row(const SampleMatrix& s, Eigen::Index r) { return s.row(r).transpose(); }

}  // namespace

TEST(KohonenLattice, RectangularNeighboursAreTheFourAtDistanceOne) {
  KohonenMap m(12, 8, Topology::kRectangular, 7, 2.5);
  EXPECT_EQ(m.nodeCount(), 96);
  const int centre = 3 * 12 + 5;  // row 3, column 5
  std::set<int> n;
  for (int j = 0; j < m.nodeCount(); ++j)
    if (m.adjacent(centre, j)) n.insert(j);
  EXPECT_EQ(n, (std::set<int>{centre - 1, centre + 1, centre - 12, centre + 12}));
  EXPECT_FALSE(m.adjacent(centre, centre));
  EXPECT_FALSE(m.adjacent(centre, centre + 13));  // diagonal
  EXPECT_EQ(m.position(centre), Eigen::Vector2d(5, 3));
}

TEST(KohonenLattice, HexagonalNeighboursAreTheSixAroundBothRowParities) {
  KohonenMap m(12, 8, Topology::kHexagonal, 7, 2.5);
  // Odd rows are shifted half a spacing to the right: an odd-row node touches columns c and c+1 of
  // the rows above and below, an even-row node columns c-1 and c.
  const int odd = 3 * 12 + 5;
  std::set<int> n_odd;
  for (int j = 0; j < m.nodeCount(); ++j)
    if (m.adjacent(odd, j)) n_odd.insert(j);
  EXPECT_EQ(n_odd, (std::set<int>{odd - 1, odd + 1, 2 * 12 + 5, 2 * 12 + 6, 4 * 12 + 5, 4 * 12 + 6}));
  const int even = 4 * 12 + 5;
  std::set<int> n_even;
  for (int j = 0; j < m.nodeCount(); ++j)
    if (m.adjacent(even, j)) n_even.insert(j);
  EXPECT_EQ(n_even, (std::set<int>{even - 1, even + 1, 3 * 12 + 4, 3 * 12 + 5, 5 * 12 + 4, 5 * 12 + 5}));
  EXPECT_NEAR(m.position(odd).x(), 5.5, 1e-12);
  EXPECT_NEAR(m.position(odd).y(), 3 * std::sqrt(3.0) / 2, 1e-12);
}

TEST(KohonenMap, RejectsBadShapes) {
  EXPECT_THROW(KohonenMap(0, 8, Topology::kRectangular, 7, 2.5), std::invalid_argument);
  EXPECT_THROW(KohonenMap(12, 8, Topology::kRectangular, 0, 2.5), std::invalid_argument);
  EXPECT_THROW(KohonenMap(12, 8, Topology::kRectangular, 7, 0.0), std::invalid_argument);
  EXPECT_THROW(KohonenMap(12, 8, Topology::kRectangular, 7, NAN), std::invalid_argument);
  KohonenMap m(2, 2, Topology::kRectangular, 7, 2.5);
  EXPECT_THROW(m.setWeights(Eigen::MatrixXd::Zero(3, 7)), std::invalid_argument);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  EXPECT_THROW(m.update(zero.data(), 4, 0.1, 1.0), std::out_of_range);
}

TEST(KohonenMap, NormalisesByMaxRangeWithClamping) {
  KohonenMap m(2, 2, Topology::kRectangular, 7, 2.5);
  Eigen::VectorXd d(7);
  d << 0.0, 1.25, 2.5, 3.0, -1.0, INFINITY, 0.5;
  const Eigen::VectorXd x = m.normalise(d);
  EXPECT_DOUBLE_EQ(x[0], 0.0);
  EXPECT_DOUBLE_EQ(x[1], 0.5);
  EXPECT_DOUBLE_EQ(x[2], 1.0);
  EXPECT_DOUBLE_EQ(x[3], 1.0);
  EXPECT_DOUBLE_EQ(x[4], 0.0);
  EXPECT_DOUBLE_EQ(x[5], 1.0);
  EXPECT_DOUBLE_EQ(x[6], 0.2);
}

TEST(KohonenMap, WinnerIsTheNearestNodeAndTiesGoToTheLowestIndex) {
  // 5 nodes: not a multiple of the 8-node block, so the padding is exercised too.
  KohonenMap m(5, 1, Topology::kRectangular, 7, 2.5);
  Eigen::MatrixXd w(5, 7);
  for (int n = 0; n < 5; ++n) w.row(n).setConstant(0.2 * n);
  m.setWeights(w);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(7, 0.61);
  Winner win = m.winner(x);
  EXPECT_EQ(win.node, 3);
  EXPECT_NEAR(win.squared_distance, 7 * 0.01 * 0.01, 1e-12);
  x.setConstant(5.0);  // far beyond every node: still a real node, never the padding
  EXPECT_EQ(m.winner(x).node, 4);
  x.setConstant(0.3);  // exactly between nodes 1 and 2
  w.row(2).setConstant(0.4);
  w.row(1).setConstant(0.2);
  m.setWeights(w);
  EXPECT_EQ(m.winner(x).node, 1);
  const auto two = m.twoBest(x.data());
  EXPECT_EQ(two.first.node, 1);
  EXPECT_EQ(two.second.node, 2);
  x(0) = NAN;
  EXPECT_EQ(m.winner(x).node, -1);
}

TEST(KohonenMap, WinnerSearchAgreesWithBruteForce) {
  KohonenMap m(12, 8, Topology::kHexagonal, 7, 2.5);
  m.initRandom(7);
  const Eigen::MatrixXd w = m.weights();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  for (int i = 0; i < 2000; ++i) {
    Eigen::VectorXd x(7);
    for (int d = 0; d < 7; ++d) x[d] = u(rng);
    Eigen::Index best;
    const double d2 = (w.rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff(&best);
    const Winner win = m.winner(x);
    ASSERT_EQ(win.node, best);
    ASSERT_NEAR(win.squared_distance, d2, 1e-12);
  }
}

TEST(KohonenMap, UpdateFollowsTheGaussianNeighbourhoodOnBothLattices) {
  for (const Topology topo : {Topology::kRectangular, Topology::kHexagonal}) {
    KohonenMap m(12, 8, topo, 7, 2.5);
    m.initRandom(11);
    const Eigen::MatrixXd before = m.weights();
    Eigen::VectorXd x(7);
    x << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
    const int win = 3 * 12 + 4;
    const double eta = 0.3, sigma = 1.7;
    m.update(x.data(), win, eta, sigma);
    const Eigen::MatrixXd after = m.weights();
    for (int n = 0; n < m.nodeCount(); ++n) {
      const double d2 = (m.position(n) - m.position(win)).squaredNorm();
      const double g = eta * std::exp(-d2 / (2 * sigma * sigma));
      const Eigen::RowVectorXd expected = before.row(n) + g * (x.transpose() - before.row(n));
      ASSERT_LT((after.row(n) - expected).cwiseAbs().maxCoeff(), 1e-13) << "node " << n << " " << topologyName(topo);
    }
  }
}

TEST(KohonenTraining, RecoversClustersOfSyntheticData) {
  const auto centres = fourCentres();
  std::vector<int> labels;
  const SampleMatrix data = clusters(centres, 500, 0.02, &labels, 5);
  for (const Topology topo : {Topology::kRectangular, Topology::kHexagonal}) {
    KohonenMap m(6, 4, topo, 7, 2.5);
    SomTrainConfig cfg;
    cfg.epochs = 5;
    cfg.seed = 9;
    const TrainResult res = trainOnline(m, data, cfg);
    EXPECT_EQ(res.samples, 2000u);
    EXPECT_EQ(res.updates, 10000u);
    // Every centre is represented by a node close to it ...
    std::vector<int> centre_node;
    for (const auto& c : centres) {
      const Winner w = m.winner(c);
      EXPECT_LT(std::sqrt(w.squared_distance), 0.08) << topologyName(topo);
      centre_node.push_back(w.node);
    }
    // ... the clusters land on disjoint sets of nodes, and each sample's winner is nearest its own centre.
    std::vector<std::set<int>> nodes(centres.size());
    for (Eigen::Index r = 0; r < data.rows(); ++r) {
      const int n = m.winner(row(data, r)).node;
      nodes[labels[r]].insert(n);
      int nearest = 0;
      for (std::size_t c = 1; c < centres.size(); ++c)
        if ((m.weight(n) - centres[c]).norm() < (m.weight(n) - centres[nearest]).norm()) nearest = static_cast<int>(c);
      ASSERT_EQ(nearest, labels[r]);
    }
    for (std::size_t a = 0; a < centres.size(); ++a)
      for (std::size_t b = a + 1; b < centres.size(); ++b)
        for (int n : nodes[a]) EXPECT_EQ(nodes[b].count(n), 0u);
    EXPECT_LT(res.quantization_error, 0.08);
  }
}

TEST(KohonenTraining, QuantizationErrorFallsDuringTraining) {
  std::vector<int> labels;
  const SampleMatrix data = clusters(fourCentres(), 500, 0.05, &labels, 6);
  for (const char* init : {"random", "samples", "linear"}) {
    KohonenMap m(12, 8, Topology::kRectangular, 7, 2.5);
    SomTrainConfig cfg;
    cfg.epochs = 8;
    cfg.init = init;
    cfg.history_points = 8;
    const TrainResult res = trainOnline(m, data, cfg);
    ASSERT_EQ(res.history.size(), 9u);
    EXPECT_EQ(res.history.front().updates, 0u);
    EXPECT_EQ(res.history.back().updates, res.updates);
    // Falling over the schedule: early on the wide neighbourhood pulls the whole map together (which
    // raises the error of an initialisation that already sits on samples), then it falls steadily.
    if (std::string(init) != "samples") {
      EXPECT_LT(res.history.back().quantization_error, 0.5 * res.history.front().quantization_error) << init;
    }
    EXPECT_LT(res.history.back().quantization_error, 0.4 * res.history[1].quantization_error) << init;
    for (std::size_t i = res.history.size() / 2; i + 1 < res.history.size(); ++i)
      EXPECT_LE(res.history[i + 1].quantization_error, res.history[i].quantization_error + 1e-12) << init << " " << i;
    EXPECT_NEAR(res.quantization_error, m.quantizationError(data), 1e-15);
  }
}

TEST(KohonenTraining, SameSeedSameMapOtherSeedOtherMap) {
  std::vector<int> labels;
  const SampleMatrix data = clusters(fourCentres(), 200, 0.05, &labels, 1);
  SomTrainConfig cfg;
  cfg.epochs = 2;
  cfg.init = "samples";
  KohonenMap a(12, 8, Topology::kRectangular, 7, 2.5), b = a, c = a;
  trainOnline(a, data, cfg);
  trainOnline(b, data, cfg);
  cfg.seed = 2;
  trainOnline(c, data, cfg);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(KohonenTraining, RefusesEmptyOrMismatchedData) {
  KohonenMap m(4, 4, Topology::kRectangular, 7, 2.5);
  EXPECT_THROW(trainOnline(m, SampleMatrix(0, 7), SomTrainConfig()), std::invalid_argument);
  EXPECT_THROW(trainOnline(m, SampleMatrix::Zero(10, 6), SomTrainConfig()), std::invalid_argument);
}

TEST(KohonenQuality, TopographicErrorUsesTheLatticeNeighbours) {
  // Two nodes hold the only weights near the sample; whether that is a topographic error depends on
  // whether they are neighbours: (col 0, row 1) and (col 1, row 0) touch on a hexagonal lattice
  // (odd rows shifted right) but are diagonal on a rectangular one.
  for (const Topology topo : {Topology::kRectangular, Topology::kHexagonal}) {
    KohonenMap m(4, 3, topo, 7, 2.5);
    Eigen::MatrixXd w = Eigen::MatrixXd::Constant(12, 7, 5.0);
    const int a = 1 * 4 + 0, b = 0 * 4 + 1;
    w.row(a).setConstant(0.50);
    w.row(b).setConstant(0.52);
    m.setWeights(w);
    SampleMatrix s = SampleMatrix::Constant(1, 7, 0.49);
    EXPECT_DOUBLE_EQ(m.topographicError(s), topo == Topology::kHexagonal ? 0.0 : 1.0) << topologyName(topo);
    // (col 1, row 1) and (col 0, row 0) are neighbours on neither.
    w.row(b).setConstant(5.0);
    w.row(1 * 4 + 1).setConstant(0.50);
    w.row(a).setConstant(5.0);
    w.row(0).setConstant(0.52);
    m.setWeights(w);
    EXPECT_DOUBLE_EQ(m.topographicError(s), 1.0) << topologyName(topo);
    // Row neighbours are neighbours on both.
    w.row(0).setConstant(5.0);
    w.row(1 * 4 + 2).setConstant(0.52);
    m.setWeights(w);
    EXPECT_DOUBLE_EQ(m.topographicError(s), 0.0) << topologyName(topo);
  }
}

TEST(KohonenQuality, TrainedMapOfASmoothManifoldIsTopologicallyOrdered) {
  // Samples on a 2-D sheet in 7-D: a trained map should unfold over it with few topographic errors.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SampleMatrix s(4000, 7);
  for (int r = 0; r < 4000; ++r) {
    const double p = u(rng), q = u(rng);
    s.row(r) << p, q, 0.5 * (p + q), 1 - p, 1 - q, 0.3 + 0.4 * p, 0.7 - 0.4 * q;
  }
  for (const Topology topo : {Topology::kRectangular, Topology::kHexagonal}) {
    KohonenMap m(8, 8, topo, 7, 2.5);
    SomTrainConfig cfg;
    cfg.epochs = 10;
    const TrainResult res = trainOnline(m, s, cfg);
    EXPECT_LT(res.topographic_error, 0.15) << topologyName(topo);
    EXPECT_LT(res.quantization_error, 0.12) << topologyName(topo);
  }
}

TEST(KohonenInit, LinearInitLiesInThePrincipalPlane) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SampleMatrix s(1000, 7);
  Eigen::VectorXd dir(7);
  dir << 1, 2, 0, -1, 0.5, 0, 1;
  dir.normalize();
  for (int r = 0; r < 1000; ++r) s.row(r) = (Eigen::VectorXd::Constant(7, 0.5) + (u(rng) - 0.5) * 0.6 * dir).transpose();
  KohonenMap m(12, 8, Topology::kRectangular, 7, 2.5);
  m.initLinear(s);
  // The data is a line: every weight lies on it, spread along the longer (12-column) axis.
  for (int n = 0; n < m.nodeCount(); ++n) {
    const Eigen::VectorXd off = m.weight(n) - Eigen::VectorXd::Constant(7, 0.5);
    EXPECT_LT((off - off.dot(dir) * dir).norm(), 1e-6);
  }
  EXPECT_GT(std::abs((m.weight(0) - m.weight(11)).dot(dir)), 0.2);
  EXPECT_LT(std::abs((m.weight(0) - m.weight(7 * 12)).dot(dir)), 1e-6);
}
