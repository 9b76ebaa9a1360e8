// The sonar's echo model (faces within max_incidence of their normal, concave corners, convex edges)
// against an independent geometric model of the same rules: plain 2-D geometry (segments and circles,
// no Box2D), in hand-placed scenes whose readings are computed by hand, and over random scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

using namespace yamabico_rl::sim;

namespace {

struct P {
  double x, y;
};
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
double dot(P a, P b) { return a.x * b.x + a.y * b.y; }
double cross(P a, P b) { return a.x * b.y - a.y * b.x; }
double norm(P a) { return std::hypot(a.x, a.y); }

/** What the independent model hears, and how close it came to one of its thresholds. */
struct Expected {
  double range = 0;
  Echo echo = Echo::None;
  double margin = 1e9;  //!< smallest distance to a threshold decision ([rad] of angle, [m] of range)
};

/**
 * The same rules as the simulator's sonar, written from geometry: the walls' inner faces, the box's four
 * sides and the two circles; a ray echoes from the nearest surface it crosses when within max_incidence
 * of its normal; a field corner or a box vertex inside the cone, within its range and with nothing else
 * on the segment to it, echoes at its distance; the nearest echo wins.
 */
class GeometricSonar {
 public:
  GeometricSonar(const SimConfig& c, const Scenario& s) : c_(c) {
    const double f = c.field.size;
    const P fc[4] = {{0, 0}, {f, 0}, {f, f}, {0, f}};
    for (int i = 0; i < 4; ++i) segments_.push_back({fc[i], fc[(i + 1) % 4]});
    for (const P& p : fc) corners_.push_back(p);
    circles_.push_back({{s.target_x, s.target_y}, c.field.target_diameter / 2});
    if (s.obstacle.shape == Obstacle::Shape::Box) {
      const auto bc = boxCorners(s.obstacle);
      for (int i = 0; i < 4; ++i) {
        segments_.push_back({{bc[i][0], bc[i][1]}, {bc[(i + 1) % 4][0], bc[(i + 1) % 4][1]}});
        edges_.push_back({bc[i][0], bc[i][1]});
      }
    } else if (s.obstacle.shape == Obstacle::Shape::Cylinder) {
      circles_.push_back({{s.obstacle.x, s.obstacle.y}, s.obstacle.width / 2});
    }
  }

  /** The reading of a transducer at @p o looking along @p heading [rad]. */
  Expected read(P o, double heading) const {
    const SonarConfig& sc = c_.sonar;
    const double fov = deg2rad(sc.fov_deg), cos_max = std::cos(deg2rad(sc.max_incidence_deg));
    Expected e;
    e.range = sc.max_range;
    for (int i = 0; i < sc.rays; ++i) {
      const double a = heading + (sc.rays == 1 ? 0.0 : -fov / 2 + fov * i / (sc.rays - 1));
      const P d{std::cos(a), std::sin(a)};
      double t = 0, cos_inc = 0;
      if (!nearest(o, d, sc.max_range, t, cos_inc)) continue;
      e.margin = std::min(e.margin, std::fabs(std::acos(std::min(1.0, cos_inc)) - deg2rad(sc.max_incidence_deg)));
      if (cos_inc < cos_max) continue;
      consider(e, t, Echo::Face);
    }
    points(e, o, heading, corners_, sc.corner_echo_range, Echo::Corner);
    points(e, o, heading, edges_, sc.edge_echo_range, Echo::Edge);
    return e;
  }

 private:
  struct Segment {
    P a, b;
  };
  struct Circle {
    P c;
    double r;
  };

  static void consider(Expected& e, double d, Echo kind) {
    if (kind != e.echo) e.margin = std::min(e.margin, std::fabs(d - e.range));  // which kind is nearer
    if (d < e.range) {
      e.range = d;
      e.echo = kind;
    }
  }

  /** Nearest crossing of the ray o + t d (0 < t <= len) with any surface; the cosine of its incidence. */
  bool nearest(P o, P d, double len, double& t_best, double& cos_inc) const {
    bool any = false;
    t_best = len;
    for (const Segment& s : segments_) {
      const P e = s.b - s.a;
      const double den = cross(d, e);
      if (std::fabs(den) < 1e-12) continue;
      const double t = cross(s.a - o, e) / den, u = cross(s.a - o, d) / den;
      if (t <= 1e-9 || t > t_best || u < 0 || u > 1) continue;
      t_best = t;
      cos_inc = std::fabs(cross(d, e)) / norm(e);  // |cos| of the angle between the ray and the normal
      any = true;
    }
    for (const Circle& c : circles_) {
      const P oc = o - c.c;
      const double b = dot(oc, d), q = dot(oc, oc) - c.r * c.r, disc = b * b - q;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      if (t <= 1e-9 || t > t_best) continue;
      t_best = t;
      const P hit{o.x + t * d.x - c.c.x, o.y + t * d.y - c.c.y};
      cos_inc = -dot(d, hit) / norm(hit);
      any = true;
    }
    return any;
  }

  void points(Expected& e, P o, double heading, const std::vector<P>& at, double range, Echo kind) const {
    if (range <= 0) return;
    const double half = deg2rad(c_.sonar.fov_deg) / 2;
    for (const P& p : at) {
      const P v = p - o;
      const double d = norm(v);
      const double off = std::fabs(wrapAngle(std::atan2(v.y, v.x) - heading));
      if (d <= range + 2e-3) e.margin = std::min(e.margin, std::fabs(off - half));
      if (off <= half + 2e-3) e.margin = std::min(e.margin, std::fabs(d - range));
      if (off > half || d > range) continue;
      double t = 0, cos_inc = 0;
      const P dir{v.x / d, v.y / d};
      if (nearest(o, dir, d, t, cos_inc)) {
        e.margin = std::min(e.margin, std::fabs(t - (d - 0.01)));
        if (t < d - 0.01) continue;  // something else in front of it (the simulator's 1 cm tolerance)
      }
      consider(e, d, kind);
    }
  }

  SimConfig c_;
  std::vector<Segment> segments_;
  std::vector<Circle> circles_;
  std::vector<P> corners_, edges_;
};

Scenario robotAt(double x, double y, double theta_deg) {
  Scenario s;
  s.robot = Pose2D{x, y, deg2rad(theta_deg)};
  s.target_x = 2.6;  // out of the way in a corner unless a test moves it
  s.target_y = 2.6;
  return s;
}

std::vector<SonarReading> exact(const SimConfig& c, const Scenario& s) {
  World w(c);
  w.reset(s);
  std::vector<SonarReading> r;
  w.sonarExact(r);
  return r;
}

/** The independent model's reading of sonar i in scenario s. */
Expected model(const SimConfig& c, const Scenario& s, int i) {
  const double heading = s.robot.theta + deg2rad(c.sonar.first_angle_deg + i * c.sonar.spacing_deg);
  const P o{s.robot.x + c.sonar.ring_radius * std::cos(heading), s.robot.y + c.sonar.ring_radius * std::sin(heading)};
  return GeometricSonar(c, s).read(o, heading);
}

/** The transducer position of sonar i. */
P transducer(const SimConfig& c, const Scenario& s, int i) {
  const double heading = s.robot.theta + deg2rad(c.sonar.first_angle_deg + i * c.sonar.spacing_deg);
  return {s.robot.x + c.sonar.ring_radius * std::cos(heading), s.robot.y + c.sonar.ring_radius * std::sin(heading)};
}

}  // namespace

TEST(SonarEchoes, TheShippedDefaultsHearCornersAndEdges) {
  const SimConfig c;
  EXPECT_DOUBLE_EQ(c.sonar.max_incidence_deg, 20.0);
  EXPECT_DOUBLE_EQ(c.sonar.corner_echo_range, c.sonar.max_range);  // a corner as strong as a face
  EXPECT_GT(c.sonar.edge_echo_range, 0.0);
  EXPECT_LT(c.sonar.edge_echo_range, c.sonar.max_range);  // an edge weaker: a shorter range
  EXPECT_STREQ(echoName(Echo::Edge), "edge");
  EXPECT_STREQ(echoName(Echo::Corner), "corner");
  EXPECT_STREQ(echoName(Echo::Face), "face");
  EXPECT_STREQ(echoName(Echo::None), "none");
}

TEST(SonarEchoes, AnEdgeSeenAtSixtyDegreesEchoesFromTheEdge) {
  // Sonar 5 looks 60 deg left of the heading. A 0.3 m box stands corner-on to it: its near vertical edge
  // on that sonar's axis 0.6 m from the transducer, its two sides 45 deg off the axis (45 +- 15 deg off
  // every ray: both silent). Only the edge echoes, at its distance.
  const SimConfig c;
  Scenario s = robotAt(1.0, 0.8, 0.0);
  const P o = transducer(c, s, 5);
  const double axis = deg2rad(60.0), d = 0.6, half_diag = 0.15 * std::sqrt(2.0);
  s.obstacle.shape = Obstacle::Shape::Box;
  s.obstacle.width = s.obstacle.height = 0.3;
  s.obstacle.x = o.x + (d + half_diag) * std::cos(axis);
  s.obstacle.y = o.y + (d + half_diag) * std::sin(axis);
  s.obstacle.theta = axis + deg2rad(45.0);  // a diagonal along the axis: the near vertex points at the sonar
  const std::vector<SonarReading> r = exact(c, s);
  EXPECT_NEAR(r[5].range, d, 1e-3);
  EXPECT_EQ(r[5].echo, Echo::Edge);
  const Expected m = model(c, s, 5);
  EXPECT_NEAR(m.range, d, 1e-9);
  EXPECT_EQ(m.echo, Echo::Edge);
  // The neighbours (30 and 90 deg) have the edge 30 deg off their axes, outside their 15 deg half-cones.
  for (int i : {4, 6}) {
    EXPECT_GT(r[i].range, d + 0.1) << "sonar " << i;
    EXPECT_EQ(r[i].echo, model(c, s, i).echo) << "sonar " << i;
  }
  // The faces alone are silent: without edge echoes the sonar reads nothing there.
  SimConfig faces = c;
  faces.sonar.edge_echo_range = 0.0;
  EXPECT_EQ(exact(faces, s)[5].echo, model(faces, s, 5).echo);
  EXPECT_GT(exact(faces, s)[5].range, d + 0.1);
  // A weak echo: beyond edge_echo_range the same edge is silent.
  SimConfig shorter = c;
  shorter.sonar.edge_echo_range = d - 0.05;
  EXPECT_GT(exact(shorter, s)[5].range, d + 0.1);
  EXPECT_NE(exact(shorter, s)[5].echo, Echo::Edge);
}

TEST(SonarEchoes, ACornerHeardFromInsideAtItsDistance) {
  // Sonar 3 looks towards the field's corner (3, 3) from inside, 1.2 m away, the corner 5 deg off its axis
  // (the axis 50 deg, the walls' normals 40 and 50 deg off it: every ray meets a wall 25-65 deg off its
  // normal, silent). The corner echoes: the reading is its distance and names it.
  const SimConfig c;
  const double f = c.field.size, d = 1.2, axis = deg2rad(50.0), bearing = deg2rad(45.0);
  const P o{f - d * std::cos(bearing), f - d * std::sin(bearing)};
  Scenario s = robotAt(o.x - c.sonar.ring_radius * std::cos(axis), o.y - c.sonar.ring_radius * std::sin(axis), 50.0);
  s.target_x = 0.5;
  s.target_y = 0.5;
  const std::vector<SonarReading> r = exact(c, s);
  EXPECT_NEAR(r[3].range, d, 1e-3);
  EXPECT_EQ(r[3].echo, Echo::Corner);
  const Expected m = model(c, s, 3);
  EXPECT_NEAR(m.range, d, 1e-9);
  EXPECT_EQ(m.echo, Echo::Corner);
  // Straight into the corner along its bisector: both walls 45 deg off, silent; the corner echoes.
  Scenario b = robotAt(f - 1.0, f - 1.0, 45.0);
  b.target_x = 0.5;
  b.target_y = 0.5;
  const P ob = transducer(c, b, 3);
  const double db = std::hypot(f - ob.x, f - ob.y);
  const std::vector<SonarReading> rb = exact(c, b);
  EXPECT_NEAR(rb[3].range, db, 1e-3);
  EXPECT_EQ(rb[3].echo, Echo::Corner);
  EXPECT_EQ(model(c, b, 3).echo, Echo::Corner);
  // Corners off: the same sonar hears nothing.
  SimConfig off = c;
  off.sonar.corner_echo_range = 0.0;
  EXPECT_DOUBLE_EQ(exact(off, b)[3].range, c.sonar.max_range);
  EXPECT_EQ(exact(off, b)[3].echo, Echo::None);
}

TEST(SonarEchoes, AFaceAtFortyFiveDegreesStaysSilent) {
  // Sonar 3 faces the right wall at 45 deg incidence (30-60 deg over its rays), 1 m from it: no corner or
  // edge in its cone, so nothing echoes, with the default model as without it.
  const SimConfig c;
  const Scenario s = robotAt(2.0, 1.4, 45.0);
  const std::vector<SonarReading> r = exact(c, s);
  EXPECT_DOUBLE_EQ(r[3].range, c.sonar.max_range);
  EXPECT_EQ(r[3].echo, Echo::None);
  const Expected m = model(c, s, 3);
  EXPECT_DOUBLE_EQ(m.range, c.sonar.max_range);
  EXPECT_EQ(m.echo, Echo::None);
  // The same face head-on echoes, as a face.
  const Scenario head_on = robotAt(2.0, 1.4, 0.0);
  const P o = transducer(c, head_on, 3);
  EXPECT_NEAR(exact(c, head_on)[3].range, c.field.size - o.x, 1e-3);
  EXPECT_EQ(exact(c, head_on)[3].echo, Echo::Face);
}

TEST(SonarEchoes, ABoxBehindAnotherObjectIsNotHeard) {
  // An edge in the cone and in range, but the target stands between: the target's face echoes first.
  const SimConfig c;
  Scenario s = robotAt(0.8, 1.5, 0.0);
  s.target_x = 1.45;
  s.target_y = 1.5;
  s.obstacle.shape = Obstacle::Shape::Box;
  s.obstacle.width = s.obstacle.height = 0.2;
  s.obstacle.x = 1.95;
  s.obstacle.y = 1.5;
  s.obstacle.theta = deg2rad(45.0);
  const std::vector<SonarReading> r = exact(c, s);
  const P o = transducer(c, s, 3);
  EXPECT_NEAR(r[3].range, 1.45 - 0.2 - o.x, 1e-3);
  EXPECT_EQ(r[3].echo, Echo::Face);
}

TEST(SonarEchoes, RandomScenesAgreeWithTheGeometricModel) {
  // Every reading of 400 random scenes (the scenario generator's placements, the robot turned at random)
  // under the default model and under a longer edge range: the same range within a millimetre and the
  // same kind, except where the geometry sits within a hair of one of the rules' thresholds.
  for (double edge_range : {1.0, 2.0}) {
    SimConfig c;
    c.sonar.edge_echo_range = edge_range;
    ScenarioGenerator gen(c, 2024);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> turn(-M_PI, M_PI);
    int compared = 0, total = 0, edges = 0, corners = 0;
    World w(c);
    for (int k = 0; k < 400; ++k) {
      Scenario s = gen.next();
      s.robot.theta = turn(rng);
      try {
        w.reset(s);
      } catch (const ScenarioError&) {
        continue;  // turned, the robot touches something
      }
      std::vector<SonarReading> r;
      w.sonarExact(r);
      for (int i = 0; i < c.sonar.count; ++i) {
        ++total;
        const Expected m = model(c, s, i);
        if (m.margin < 2e-3) continue;
        ++compared;
        ASSERT_NEAR(r[i].range, m.range, 1e-3) << "scene " << k << " sonar " << i;
        ASSERT_EQ(r[i].echo, m.echo) << "scene " << k << " sonar " << i;
        edges += m.echo == Echo::Edge;
        corners += m.echo == Echo::Corner;
      }
    }
    EXPECT_GT(compared, total * 9 / 10);
    EXPECT_GT(edges, 20) << "edge range " << edge_range;
    EXPECT_GT(corners, 20) << "edge range " << edge_range;
  }
}
