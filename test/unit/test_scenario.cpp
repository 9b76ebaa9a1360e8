// Scenario files, validation and the random generator.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "yamabico_rl/sim/scenario.h"

using namespace yamabico_rl::sim;

namespace {
std::string writeTemp(const std::string& text) {
  char name[] = "/tmp/yamabico_scenario_XXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream(name) << text;
  return name;
}
}  // namespace

TEST(Scenario, LoadsTheDesignFormat) {
  const std::string path = writeTemp(
      "- robot: [0.5, 0.5, 0.785]\n"
      "  target: [2.3, 2.4]\n"
      "  obstacle: {shape: box, x: 1.5, y: 1.5, size: [0.3, 0.4], theta: 0.2}\n"
      "- robot: [0.6, 2.0, 0.0]\n"
      "  target: [2.4, 1.0]\n"
      "  obstacle: {shape: cylinder, x: 1.4, y: 1.5, diameter: 0.3}\n"
      "- robot: [0.6, 2.0, 0.0]\n"
      "  target: [2.4, 1.0]\n");
  const auto v = loadScenarios(path, SimConfig());
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].obstacle.shape, Obstacle::Shape::Box);
  EXPECT_DOUBLE_EQ(v[0].obstacle.height, 0.4);
  EXPECT_DOUBLE_EQ(v[0].obstacle.theta, 0.2);
  EXPECT_EQ(v[1].obstacle.shape, Obstacle::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(v[1].obstacle.width, 0.3);
  EXPECT_EQ(v[2].obstacle.shape, Obstacle::Shape::None);
  std::remove(path.c_str());
}

TEST(Scenario, SaveLoadRoundTrip) {
  ScenarioGenerator g(SimConfig(), 7);
  std::vector<Scenario> v;
  for (int i = 0; i < 20; ++i) v.push_back(g.next());
  const std::string path = writeTemp("");
  saveScenarios(path, v);
  const auto back = loadScenarios(path, SimConfig());
  ASSERT_EQ(back.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    EXPECT_NEAR(back[i].robot.x, v[i].robot.x, 1e-5);
    EXPECT_NEAR(back[i].robot.theta, v[i].robot.theta, 1e-5);
    EXPECT_NEAR(back[i].obstacle.y, v[i].obstacle.y, 1e-5);
    EXPECT_EQ(back[i].obstacle.shape, v[i].obstacle.shape);
  }
  std::remove(path.c_str());
  // A cylinder's heading means nothing: it reads as 0, as it is written, so the file reads back the same.
  const std::string cyl = writeTemp("- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: cylinder, x: 2, y: 1, diameter: 0.3, theta: 1.2}\n");
  const auto once = loadScenarios(cyl, SimConfig());
  saveScenarios(cyl, once);
  const auto twice = loadScenarios(cyl, SimConfig());
  ASSERT_EQ(twice.size(), 1u);
  EXPECT_EQ(once[0].obstacle.theta, 0.0);
  EXPECT_EQ(twice[0].obstacle.theta, once[0].obstacle.theta);
  EXPECT_EQ(twice[0].obstacle.width, once[0].obstacle.width);
  std::remove(cyl.c_str());
}

struct BadCase {
  const char* text;
  const char* message;
};

TEST(Scenario, BadFilesAreRefusedNamingTheScenario) {
  const BadCase cases[] = {
      {"- robot: [0.1, 1.5, 0]\n  target: [2, 2]\n", "scenario 0: the robot is not inside the field"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n- robot: [1, 1, 0]\n  target: [1.3, 1]\n",
       "scenario 1: the robot overlaps the target"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: box, x: 1.1, y: 1, size: [0.2, 0.2]}\n",
       "the robot overlaps the obstacle"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: cylinder, x: 2.9, y: 1, diameter: 0.4}\n",
       "the obstacle is not inside the field"},
      {"- robot: [1, 1, 0]\n  target: [3.5, 2]\n", "the target is not inside the field"},
      {"- robot: [1, 1]\n  target: [2, 2]\n", "'robot' must be a list of 3 numbers"},
      {"- robot: [1, 1, x]\n  target: [2, 2]\n", "'robot' must be a list of 3 numbers"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: pyramid, x: 1, y: 2}\n", "unknown obstacle shape"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: box, x: 1.5}\n", "obstacle needs 'y'"},
      {"- robot: [1, 1, 0]\n  targt: [2, 2]\n", "unknown key 'targt'"},
      {"- robot: [1, 1, .nan]\n  target: [2, 2]\n", "non-finite"},
      {"robot: [1, 1, 0]\n", "expected a list of scenarios"},
      {"- [1, 2\n", "cannot read scenario file"},
      // found by fuzz/fuzz_scenarios: a map as a key escaped as YAML::TypedBadConversion
      {"[{robot: [1.0, 1.5, 0.5], target: [2.5, 0.5], !tslbcae: {\272.2}}]\n", "scenario 0: a key that is not a name"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  [x]: 1\n", "scenario 0: a key that is not a name"},
      // found by fuzz/fuzz_scenarios: a cylinder's size was accepted and lost in the round trip
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: cylinder, x: 2, y: 1, diameter: 0.3, size: [0.3, 0.5]}\n",
       "a cylinder obstacle takes 'diameter', not 'size'"},
      {"- robot: [1, 1, 0]\n  target: [2, 2]\n  obstacle: {shape: box, x: 2, y: 1, diameter: 0.3}\n",
       "a box obstacle takes 'size: [w, h]', not 'diameter'"},
  };
  for (const BadCase& c : cases) {
    const std::string path = writeTemp(c.text);
    try {
      loadScenarios(path, SimConfig());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
  }
}

TEST(Scenario, GeneratorIsSeededValidAndHonoursTheBetweenShare) {
  SimConfig c;
  c.scenarios.between_share = 0.5;
  ScenarioGenerator a(c, 42), b(c, 42), other(c, 43);
  int between = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Scenario s = a.next();
    const Scenario t = b.next();
    EXPECT_EQ(s.robot.x, t.robot.x);
    EXPECT_EQ(s.obstacle.x, t.obstacle.x);
    EXPECT_EQ(validateScenario(s, c), "");
    const double d = std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y);
    EXPECT_GE(d, c.scenarios.min_target_distance - 1e-9);
    EXPECT_LE(d, c.scenarios.max_target_distance + 1e-9);
    between += obstacleBetween(s, c);
  }
  EXPECT_NE(other.next().robot.x, ScenarioGenerator(c, 42).next().robot.x);
  // Short start distances cannot fit an obstacle in between; the rest honour the share.
  EXPECT_GT(between, n * 0.35);
  EXPECT_LT(between, n * 0.55);
}

TEST(Scenario, VisibleShareAndPathOnHandMadeGeometry) {
  SimConfig c;  // target diameter 0.4, robot 0.4 wide
  Scenario s;
  s.robot = {0.5, 1.5, 0.0};
  s.target_x = 2.5;
  s.target_y = 1.5;
  EXPECT_DOUBLE_EQ(visibleShare(s, c), 1.0);  // no obstacle
  EXPECT_FALSE(obstacleInPath(s, c));
  s.obstacle.shape = Obstacle::Shape::Cylinder;
  s.obstacle.width = s.obstacle.height = 0.5;
  s.obstacle.x = 1.5;
  s.obstacle.y = 1.5;  // halfway, 0.5 wide: hides the whole target (0.4 wide, twice as far)
  EXPECT_DOUBLE_EQ(visibleShare(s, c), 0.0);
  EXPECT_TRUE(obstacleInPath(s, c));
  EXPECT_TRUE(obstacleBetween(s, c));
  EXPECT_EQ(scenarioKind(s, c), ScenarioKind::BetweenHidden);
  EXPECT_STREQ(scenarioKindName(scenarioKind(s, c)), "between_hidden");
  s.obstacle.width = s.obstacle.height = 0.12;  // halfway, 0.12 wide: on the line, part of the target still seen
  EXPECT_TRUE(obstacleBetween(s, c));
  EXPECT_GT(visibleShare(s, c), 0.0);
  EXPECT_EQ(scenarioKind(s, c), ScenarioKind::BetweenVisible);
  EXPECT_STREQ(scenarioKindName(ScenarioKind::BetweenVisible), "between_visible");
  s.obstacle.width = s.obstacle.height = 0.2;
  s.obstacle.y = 1.5 + 0.15;  // off the centre line, in the robot's path (0.15 < 0.2 + 0.1), hiding part of the target
  EXPECT_FALSE(obstacleBetween(s, c));
  EXPECT_TRUE(obstacleInPath(s, c));
  const double share = visibleShare(s, c);
  EXPECT_GT(share, 0.0);
  EXPECT_LT(share, 1.0);
  s.obstacle.y = 1.5 + 0.5;  // beside the path
  EXPECT_FALSE(obstacleInPath(s, c));
  EXPECT_DOUBLE_EQ(visibleShare(s, c), 1.0);
  EXPECT_EQ(scenarioKind(s, c), ScenarioKind::Clear);
  EXPECT_STREQ(scenarioKindName(ScenarioKind::Clear), "clear");
}

TEST(Scenario, VisibleModeKeepsTheTargetInSightAndTheObstacleInThePath) {
  SimConfig c;
  c.scenarios.between_share = 0.5;
  c.scenarios.min_visible_share = 0.3;
  ScenarioGenerator g(c, 5);
  int in_path = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    const Scenario s = g.next();
    EXPECT_EQ(validateScenario(s, c), "");
    EXPECT_GE(visibleShare(s, c), 0.3);
    if (obstacleInPath(s, c)) {
      ++in_path;
      EXPECT_GE(std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y), 1.0 - 1e-9);
    }
  }
  // The share asked for is kept: the visibility rule redraws a scenario of the same kind.
  EXPECT_GT(in_path, n * 0.45);
  EXPECT_LT(in_path, n * 0.6);
}

TEST(Scenario, EasyMissionsStartNearAndFaceTheTarget) {
  SimConfig c;
  ScenarioGenerator g(c, 3);
  for (int i = 0; i < 200; ++i) {
    const Scenario s = g.nextAtDistance(0.5, 0.2);
    EXPECT_NEAR(std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y), 0.5, 1e-9);
    const double bearing = std::atan2(s.target_y - s.robot.y, s.target_x - s.robot.x);
    EXPECT_LE(std::fabs(wrapAngle(bearing - s.robot.theta)), 0.2 + 1e-9);
    EXPECT_EQ(validateScenario(s, c), "");
  }
}
