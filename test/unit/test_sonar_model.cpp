// Sonar ring model: range to a wall, specular reflection, cone, corner echoes, noise.
#include <gtest/gtest.h>

#include <cmath>

#include "yamabico_rl/sim/world.h"

using namespace yamabico_rl::sim;

namespace {
Scenario facing(double x, double y, double theta) {
  Scenario s;
  s.robot = Pose2D{x, y, theta};
  s.target_x = 0.4;  // out of the way in a corner
  s.target_y = 2.6;
  return s;
}

/** The exact sonar readings of a world built with `c` and reset to `s`. */
std::vector<SonarReading> readings(const SimConfig& c, const Scenario& s) {
  World w(c);
  w.reset(s);
  std::vector<SonarReading> r;
  w.sonarExact(r);
  return r;
}
}  // namespace

TEST(Sonar, TwelveAtThirtyDegreesFrontOnesFirst) {
  World w{SimConfig()};
  w.reset(facing(1.5, 1.0, 0.0));
  std::vector<SonarReading> r;
  w.sonarExact(r);
  ASSERT_EQ(r.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(r[i].index, i);
    EXPECT_NEAR(std::cos(r[i].angle), std::cos(deg2rad(-90.0 + 30.0 * i)), 1e-9);
    EXPECT_NEAR(std::sin(r[i].angle), std::sin(deg2rad(-90.0 + 30.0 * i)), 1e-9);
  }
  EXPECT_NEAR(r[3].angle, 0.0, 1e-12);  // straight ahead
}

TEST(Sonar, FacingAWallReadsItsDistanceWithinOneCentimetre) {
  SimConfig c;
  World w(c);
  for (double d : {0.15, 0.5, 1.0, 1.7, 2.2}) {
    // Sonar 3 looks along the heading; its transducer is ring_radius ahead of the centre.
    w.reset(facing(3.0 - d - c.sonar.ring_radius, 1.0, 0.0));
    std::vector<SonarReading> r;
    w.sonarExact(r);
    EXPECT_NEAR(r[3].range, d, 0.01) << "wall at " << d;
    EXPECT_NEAR(r[3].pose.x, 3.0 - d, 1e-6);
    EXPECT_NEAR(r[3].pose.y, 1.0, 1e-6);
  }
}

TEST(Sonar, FiftyDegreesIncidenceOnAWallReadsMaximumRange) {
  SimConfig c;
  World w(c);
  // Robot near the right wall, heading 50 deg away from the wall's normal (+x).
  w.reset(facing(2.2, 0.9, deg2rad(50.0)));
  std::vector<SonarReading> r;
  w.sonarExact(r);
  EXPECT_DOUBLE_EQ(r[3].range, c.sonar.max_range);
  // The sonar 30 deg to its right meets the same wall at 20 deg +- 15 deg: some rays echo.
  EXPECT_LT(r[2].range, 1.5);
}

TEST(Sonar, NothingInRangeReadsMaximumRange) {
  SimConfig c;
  c.field.size = 8.0;
  c.scenarios.max_target_distance = 7.0;
  World w(c);
  w.reset(facing(4.0, 4.0, 0.0));
  std::vector<SonarReading> r;
  w.sonarExact(r);
  EXPECT_DOUBLE_EQ(r[3].range, c.sonar.max_range);
}

TEST(Sonar, SeesTheCylindricalTargetAtAnyIncidence) {
  SimConfig c;
  World w(c);
  Scenario s = facing(1.0, 1.5, 0.0);
  s.target_x = 2.0;
  s.target_y = 1.5;
  w.reset(s);
  std::vector<SonarReading> r;
  w.sonarExact(r);
  // Target surface at 2.0 - 0.2 = 1.8; transducer at 1.2: 0.6 m.
  EXPECT_NEAR(r[3].range, 0.6, 0.01);
}

TEST(Sonar, ABoxCornerOnIsSilentUnlessEdgesEcho) {
  // A 0.3 m box turned 45 deg, a corner towards the robot: every ray of the front cone meets a face
  // 30-60 deg off its normal, so the faces reflect it away; only the box's vertical edge can echo.
  Scenario s = facing(1.0, 1.5, 0.0);
  s.obstacle.shape = Obstacle::Shape::Box;
  s.obstacle.x = 1.8;
  s.obstacle.y = 1.5;
  s.obstacle.width = s.obstacle.height = 0.3;
  s.obstacle.theta = deg2rad(45.0);
  const double corner = 1.8 - 0.15 * std::sqrt(2.0) - 1.2;  // the near corner from sonar 3's transducer
  SimConfig c;
  c.sonar.edge_echo_range = 0.0;
  EXPECT_DOUBLE_EQ(readings(c, s)[3].range, c.sonar.max_range);  // faces only
  c.sonar.edge_echo_range = 1.0;
  const std::vector<SonarReading> r = readings(c, s);
  EXPECT_NEAR(r[3].range, corner, 1e-3);
  EXPECT_EQ(r[3].echo, Echo::Edge);
  // the corner is about 45 deg off the axes of sonars 2 and 4 (15 deg half-cones): they do not hear it
  EXPECT_GT(r[2].range, corner + 0.1);
  EXPECT_GT(r[4].range, corner + 0.1);
  c.sonar.edge_echo_range = corner - 0.05;  // an edge beyond the range stays silent
  EXPECT_DOUBLE_EQ(readings(c, s)[3].range, c.sonar.max_range);
}

TEST(Sonar, ACornerEchoesOnlyInLineOfSight) {
  // Sonar 3 looks into the field's corner (0, 0) at 45 deg to both walls: the walls are silent, the
  // corner echoes. A long thin box across the line of sight, its face 40 deg off the rays (silent too)
  // and its own corners outside the cone, hides the corner: nothing echoes.
  SimConfig c;
  c.sonar.corner_echo_range = 2.5;
  const Scenario free = facing(1.2, 1.2, deg2rad(225.0));
  const double tx = 1.2 - c.sonar.ring_radius / std::sqrt(2.0);  // sonar 3's transducer at (tx, tx)
  EXPECT_NEAR(readings(c, free)[3].range, tx * std::sqrt(2.0), 1e-3);
  Scenario hidden = free;
  hidden.obstacle.shape = Obstacle::Shape::Box;
  hidden.obstacle.x = hidden.obstacle.y = 0.7;
  hidden.obstacle.width = 0.8;
  hidden.obstacle.height = 0.1;
  hidden.obstacle.theta = deg2rad(175.0);
  EXPECT_DOUBLE_EQ(readings(c, hidden)[3].range, c.sonar.max_range);
}

TEST(Sonar, NoiseIsSeededAndBounded) {
  SimConfig c;
  c.sonar.noise_stddev = 0.05;
  c.sonar.dropout_prob = 0.1;
  World a(c), b(c);
  a.reset(facing(1.5, 1.5, 0.3));
  b.reset(facing(1.5, 1.5, 0.3));
  std::vector<double> ra, rb;
  for (int i = 0; i < 20; ++i) {
    a.sonarRanges(ra);
    b.sonarRanges(rb);
    EXPECT_EQ(ra, rb);
    for (double x : ra) {
      EXPECT_GE(x, c.sonar.min_range);
      EXPECT_LE(x, c.sonar.max_range);
    }
  }
}
