// The zone split and the 7-bit near code on hand-made readings, including the documented edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "yamabico_rl/sonar/exploration_data.h"
#include "yamabico_rl/sonar/sonar_state.h"

using namespace yamabico_rl;
using namespace yamabico_rl::sonar;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SonarQuantizer makeQuantizer() {
  KohonenMap m(12, 8, Topology::kRectangular, 7, 2.5);
  m.initRandom(3);
  return SonarQuantizer(m);
}

std::array<double, 7> all(double d) {
  std::array<double, 7> a;
  a.fill(d);
  return a;
}

}  // namespace

TEST(SonarState, DefaultMapGives224States) {
  const SonarQuantizer q = makeQuantizer();
  EXPECT_EQ(q.stateCount(), 224);
  EXPECT_EQ(q.firstNearState(), 96);
  EXPECT_EQ(q.config().near_threshold, 0.20);
}

TEST(SonarState, FarZoneIsTheMapWinner) {
  const SonarQuantizer q = makeQuantizer();
  const std::array<double, 7> r = {1.0, 0.25, 2.4, 0.9, 0.21, 1.7, 2.5};
  const SonarState s = q.quantize(r);
  EXPECT_EQ(s.zone, Zone::kFar);
  Eigen::VectorXd x(7);
  for (int i = 0; i < 7; ++i) x[i] = r[i] / 2.5;
  const Winner w = q.map().winner(x);
  EXPECT_EQ(s.winner, w.node);
  EXPECT_EQ(s.state, w.node);
  EXPECT_EQ(s.code, 0);
  EXPECT_NEAR(s.distance, std::sqrt(w.squared_distance), 1e-15);
  EXPECT_EQ(s.invalid_mask, 0);
  EXPECT_EQ(s.clamped_mask, 0);
  EXPECT_GE(s.state, 0);
  EXPECT_LT(s.state, 96);
}

TEST(SonarState, NearZoneCodeHasOneBitPerSonarRightToLeft) {
  const SonarQuantizer q = makeQuantizer();
  for (int i = 0; i < 7; ++i) {
    auto r = all(1.5);
    r[i] = 0.10;
    const SonarState s = q.quantize(r);
    EXPECT_EQ(s.zone, Zone::kNear);
    EXPECT_EQ(s.code, 1 << i);
    EXPECT_EQ(s.state, 96 + (1 << i));
    EXPECT_EQ(s.winner, -1);
    EXPECT_TRUE(std::isnan(s.distance));
  }
  // Wall on the right (sonars 0..2) and something ahead-left (sonar 4).
  const std::array<double, 7> r = {0.05, 0.12, 0.19, 0.5, 0.0, 2.5, 1.0};
  const SonarState s = q.quantize(r);
  EXPECT_EQ(s.code, 0b0010111);
  EXPECT_EQ(s.state, 96 + 0b0010111);
  const SonarState everything = q.quantize(all(0.01));
  EXPECT_EQ(everything.code, 127);
  EXPECT_EQ(everything.state, 223);
}

TEST(SonarState, AReadingExactlyAtTheThresholdIsNear) {
  const SonarQuantizer q = makeQuantizer();
  auto r = all(1.0);
  r[3] = 0.20;
  EXPECT_EQ(q.quantize(r).zone, Zone::kNear);
  EXPECT_EQ(q.quantize(r).code, 1 << 3);
  // The same reading as it arrives in a float32 message field.
  r[3] = static_cast<double>(0.20f);
  EXPECT_EQ(q.quantize(r).zone, Zone::kNear);
  r[3] = std::nextafter(0.20f, 1.0f);  // the next float above D_T
  EXPECT_EQ(q.quantize(r).zone, Zone::kFar);
  r[3] = 0.2001;
  EXPECT_EQ(q.quantize(r).zone, Zone::kFar);
  r[3] = 0.1999;
  EXPECT_EQ(q.quantize(r).zone, Zone::kNear);
}

TEST(SonarState, InvalidReadingsAreOccupiedAndFlagged) {
  const SonarQuantizer q = makeQuantizer();
  for (const double bad : {kNan, -0.05, -1e9}) {
    auto r = all(1.0);
    r[5] = bad;
    const SonarState s = q.quantize(r);
    EXPECT_EQ(s.zone, Zone::kNear) << bad;
    EXPECT_EQ(s.code, 1 << 5) << bad;
    EXPECT_EQ(s.state, 96 + (1 << 5));
    EXPECT_EQ(s.invalid_mask, 1 << 5);
    EXPECT_EQ(s.clamped_mask, 0);
  }
  const SonarState s = q.quantize(all(kNan));
  EXPECT_EQ(s.state, 223);
  EXPECT_EQ(s.invalid_mask, 127);
}

TEST(SonarState, InfinitiesAndOutOfRangeReadingsAreClamped) {
  const SonarQuantizer q = makeQuantizer();
  auto r = all(1.0);
  r[0] = kInf;  // no echo: as far as the sonar sees
  r[1] = 7.5;   // beyond range
  const SonarState s = q.quantize(r);
  EXPECT_EQ(s.zone, Zone::kFar);
  EXPECT_EQ(s.clamped_mask, 0b11);
  EXPECT_EQ(s.invalid_mask, 0);
  auto at_max = all(1.0);
  at_max[0] = at_max[1] = 2.5;
  EXPECT_EQ(q.quantize(at_max).state, s.state);
  EXPECT_EQ(q.quantize(at_max).distance, s.distance);

  r = all(1.0);
  r[6] = -kInf;  // closer than the minimum range
  const SonarState n = q.quantize(r);
  EXPECT_EQ(n.zone, Zone::kNear);
  EXPECT_EQ(n.code, 1 << 6);
  EXPECT_EQ(n.clamped_mask, 1 << 6);
  EXPECT_EQ(n.invalid_mask, 0);
}

TEST(SonarState, ArbitraryGarbageNeverLeavesTheStateRange) {
  const SonarQuantizer q = makeQuantizer();
  std::mt19937_64 rng(1);
  const double specials[] = {kNan, kInf, -kInf, -1.0, 0.0, 0.2, 2.5, 1e300, -0.0, 1e-320};
  std::uniform_real_distribution<double> u(-1.0, 4.0);
  for (int i = 0; i < 20000; ++i) {
    std::array<double, 7> r;
    for (double& d : r) d = rng() % 4 == 0 ? specials[rng() % 10] : u(rng);
    const SonarState s = q.quantize(r);
    ASSERT_GE(s.state, 0);
    ASSERT_LT(s.state, q.stateCount());
    // The zone is exactly what the rules say.
    bool near = false;
    for (double d : r) near = near || std::isnan(d) || d <= 0.2 || static_cast<float>(d) <= 0.2f;
    ASSERT_EQ(s.zone == Zone::kNear, near);
    ASSERT_EQ(s.zone == Zone::kNear, s.state >= 96);
    if (s.zone == Zone::kNear) {
      ASSERT_NE(s.code, 0);
    }
  }
}

TEST(SonarState, RefusesBadConfigurations) {
  KohonenMap m(12, 8, Topology::kRectangular, 7, 2.5);
  QuantizerConfig c;
  c.near_threshold = -0.1;
  EXPECT_THROW(SonarQuantizer(m, c), ParamError);
  c.near_threshold = 2.5;  // everything would be near
  EXPECT_THROW(SonarQuantizer(m, c), ParamError);
  EXPECT_THROW(SonarQuantizer(KohonenMap(12, 8, Topology::kRectangular, 5, 2.5)), ParamError);
}

TEST(FarZoneSelection, KeepsOnlyValidFarSamples) {
  SampleMatrix d(5, 7);
  d.row(0) << 1, 1, 1, 1, 1, 1, 1;
  d.row(1) << 1, 1, 0.1, 1, 1, 1, 1;           // near
  d.row(2) << 1, 1, 1, NAN, 1, 1, 1;           // invalid
  d.row(3) << INFINITY, 3, 1, 1, 1, 1, 2.5;    // far, clamped
  d.row(4) << 1, 1, 1, 1, 1, 1, 0.2;           // at D_T: near
  const FarZoneSamples f = selectFarZone(d, 0.2, 2.5);
  EXPECT_EQ(f.rows, 5u);
  EXPECT_EQ(f.near, 2u);
  EXPECT_EQ(f.invalid, 1u);
  EXPECT_EQ(f.clamped, 1u);
  ASSERT_EQ(f.normalised.rows(), 2);
  EXPECT_DOUBLE_EQ(f.normalised(0, 0), 0.4);
  EXPECT_DOUBLE_EQ(f.normalised(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(f.normalised(1, 1), 1.0);
}
