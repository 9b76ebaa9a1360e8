// Core simulator: drive model, contacts, episode outcomes.
#include <gtest/gtest.h>

#include <cmath>

#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

using namespace yamabico_rl::sim;

namespace {

Scenario openField(double x = 1.0, double y = 1.5, double theta = 0.0) {
  Scenario s;
  s.robot = Pose2D{x, y, theta};
  s.target_x = 2.6;
  s.target_y = 2.6;
  return s;
}

SimConfig config() {
  SimConfig c;
  c.max_steps = 100000;
  return c;
}

}  // namespace

TEST(World, EqualLevelsDriveStraightAtConfiguredSpeed) {
  SimConfig c = config();
  World w(c);
  w.reset(openField(0.5, 1.0, 0.0));
  for (int i = 0; i < 10; ++i) w.step({1, 1});  // 2 s
  double v, yaw_rate;
  w.robotVelocity(v, yaw_rate);
  EXPECT_NEAR(v, c.robot.wheel_speed, 1e-3);
  EXPECT_NEAR(yaw_rate, 0.0, 1e-3);
  const Pose2D p = w.robotPose();
  // 2 s at 0.2 m/s less the acceleration ramp (0.1 s to reach full speed: 0.01 m lost).
  EXPECT_NEAR(p.x, 0.5 + 0.4 - 0.01, 0.01);
  EXPECT_NEAR(p.y, 1.0, 1e-3);
  EXPECT_NEAR(p.theta, 0.0, 1e-3);
}

TEST(World, BackwardLevelsDriveBackwards) {
  World w(config());
  w.reset(openField(1.5, 1.0, M_PI / 2));
  for (int i = 0; i < 5; ++i) w.step({-1, -1});
  EXPECT_LT(w.robotPose().y, 1.0 - 0.15);
  EXPECT_NEAR(w.robotPose().x, 1.5, 1e-3);
}

TEST(World, OppositeLevelsTurnInPlace) {
  SimConfig c = config();
  World w(c);
  w.reset(openField(1.5, 1.5, 0.0));
  for (int i = 0; i < 5; ++i) w.step({-1, 1});  // 1 s
  const Pose2D p = w.robotPose();
  EXPECT_NEAR(p.x, 1.5, 1e-3);
  EXPECT_NEAR(p.y, 1.5, 1e-3);
  const double expected_rate = 2 * c.robot.wheel_speed / c.robot.wheel_track;  // counter-clockwise
  double v, yaw_rate;
  w.robotVelocity(v, yaw_rate);
  EXPECT_NEAR(yaw_rate, expected_rate, 1e-2);
  EXPECT_GT(p.theta, 0.8 * expected_rate);
  EXPECT_LT(p.theta, expected_rate);
}

TEST(World, OneWheelTurnsAboutTheOtherWheel) {
  World w(config());
  w.reset(openField(1.5, 1.5, 0.0));
  w.step({1, 0});
  const Pose2D p = w.robotPose();
  EXPECT_LT(p.theta, 0.0);  // left wheel forward: clockwise
  EXPECT_GT(p.x, 1.5);
}

TEST(World, CannotEnterTheObstacle) {
  SimConfig c = config();
  c.collision_ends_episode = false;
  World w(c);
  Scenario s = openField(0.8, 1.5, 0.0);
  s.obstacle.shape = Obstacle::Shape::Box;
  s.obstacle.x = 1.5;
  s.obstacle.y = 1.5;
  s.obstacle.width = 0.4;
  s.obstacle.height = 0.8;
  w.reset(s);
  bool touched = false;
  for (int i = 0; i < 50; ++i) touched |= w.step({1, 1}).touched_obstacle;  // 10 s of pushing
  EXPECT_TRUE(touched);
  // Obstacle's near face at x = 1.3; the robot's front is 0.2 ahead of its centre.
  EXPECT_LE(w.robotPose().x + c.robot.length / 2, 1.3 + 0.005);
  EXPECT_GT(w.robotPose().x, 1.0);
  EXPECT_EQ(w.outcome(), Outcome::None);
}

TEST(World, CannotLeaveTheField) {
  SimConfig c = config();
  c.collision_ends_episode = false;
  World w(c);
  w.reset(openField(2.5, 1.0, 0.0));
  for (int i = 0; i < 50; ++i) w.step({1, 1});
  EXPECT_LE(w.robotPose().x + c.robot.length / 2, c.field.size + 0.005);
}

TEST(World, TouchingTheTargetIsSuccess) {
  World w(config());
  Scenario s = openField(1.0, 1.5, 0.0);
  s.target_x = 1.8;
  s.target_y = 1.5;
  w.reset(s);
  Outcome o = Outcome::None;
  int steps = 0;
  while (o == Outcome::None && steps < 100) {
    o = w.step({1, 1}).outcome;
    ++steps;
  }
  EXPECT_EQ(o, Outcome::Success);
  // Gap of 0.4 m at 0.2 m/s (4 cm per period): about 10 periods.
  EXPECT_GE(steps, 9);
  EXPECT_LE(steps, 12);
}

TEST(World, TouchingAWallIsCollisionWhenConfigured) {
  World w(config());
  w.reset(openField(2.5, 1.0, 0.0));
  Outcome o = Outcome::None;
  for (int i = 0; i < 50 && o == Outcome::None; ++i) o = w.step({1, 1}).outcome;
  EXPECT_EQ(o, Outcome::Collision);
}

TEST(World, StepLimitIsTimeout) {
  SimConfig c = config();
  c.max_steps = 7;
  World w(c);
  w.reset(openField());
  StepResult r;
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(r.outcome, Outcome::None);
    r = w.step({0, 0});
  }
  EXPECT_EQ(r.outcome, Outcome::Timeout);
  EXPECT_EQ(w.steps(), 7);
}

TEST(World, InvalidLevelsAreRefused) {
  World w(config());
  w.reset(openField());
  EXPECT_THROW(w.step({2, 0}), std::invalid_argument);
  EXPECT_THROW(w.step({0, -3}), std::invalid_argument);
}

TEST(World, BadScenarioIsRefusedAndTheWorldKeepsTheOldOne) {
  World w(config());
  w.reset(openField());
  Scenario bad = openField(0.1, 1.5, 0.0);  // sticks out of the field
  EXPECT_THROW(w.reset(bad), ScenarioError);
  EXPECT_NEAR(w.robotPose().x, 1.0, 1e-6);
}

TEST(World, ResetPlacesTheRobotExactlyAtRest) {
  World w(config());
  w.reset(openField());
  for (int i = 0; i < 5; ++i) w.step({1, -1});
  Scenario s = openField(1.25, 0.75, 2.0);
  w.reset(s);
  const Pose2D p = w.robotPose();
  EXPECT_NEAR(p.x, 1.25, 1e-6);
  EXPECT_NEAR(p.y, 0.75, 1e-6);
  EXPECT_NEAR(p.theta, 2.0, 1e-6);
  double v, r, l, rr;
  w.robotVelocity(v, r);
  w.wheelSpeeds(l, rr);
  EXPECT_EQ(v, 0.0);
  EXPECT_EQ(l, 0.0);
  EXPECT_EQ(w.steps(), 0);
}

TEST(World, SameSeedSameTrajectory) {
  SimConfig c = config();
  c.sonar.noise_stddev = 0.02;
  auto run = [&] {
    World w(c);
    w.reset(openField());
    std::vector<double> ranges, all;
    const WheelLevels cmds[] = {{1, 1}, {1, 0}, {-1, 1}, {0, 1}};
    for (int i = 0; i < 40; ++i) {
      w.step(cmds[i % 4]);
      w.sonarRanges(ranges);
      all.insert(all.end(), ranges.begin(), ranges.end());
    }
    all.push_back(w.robotPose().x);
    all.push_back(w.robotPose().theta);
    return all;
  };
  EXPECT_EQ(run(), run());
}
