#include "yamabico_rl/sim/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shapes.h"
#include "yamabico_rl/sim/scenario.h"

namespace yamabico_rl {
namespace sim {
namespace {

constexpr double kGravity = 9.81;  // [m/s^2] for the sideways friction bound
constexpr double kCornerTolerance = 0.01;  // [m] a ray that meets a surface this close before a corner still reaches it

/** Nearest hit of a ray, ignoring the robot's own body. */
class NearestHit : public b2RayCastCallback {
 public:
  explicit NearestHit(const b2Body* ignore) : ignore_(ignore) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2& point, const b2Vec2& normal, float fraction) override {
    if (fixture->GetBody() == ignore_) return -1.0f;  // pass through the robot itself
    hit = true;
    this->point = point;
    this->normal = normal;
    this->fraction = fraction;
    return fraction;  // clip the ray: only nearer hits are reported from now on
  }
  bool hit = false;
  b2Vec2 point{0, 0};
  b2Vec2 normal{0, 0};
  float fraction = 1.0f;

 private:
  const b2Body* ignore_;
};

double approach(double value, double target, double max_delta) {
  if (target > value) return std::min(target, value + max_delta);
  return std::max(target, value - max_delta);
}

double clampAbs(double v, double bound) { return std::max(-bound, std::min(bound, v)); }

}  // namespace

const char* echoName(Echo e) {
  switch (e) {
    case Echo::Face: return "face";
    case Echo::Corner: return "corner";
    case Echo::Edge: return "edge";
    case Echo::None: break;
  }
  return "none";
}

World::World(const SimConfig& config) : config_(config), camera_(config.camera, config.field), noise_rng_(config.seed) {
  config_.check();
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));  // seen from above: no gravity in the plane
  const int rays = config_.sonar.rays;
  const double fov = deg2rad(config_.sonar.fov_deg);
  for (int i = 0; i < rays; ++i) {
    ray_offsets_.push_back(rays == 1 ? 0.0 : -fov / 2 + fov * i / (rays - 1));
  }
  for (int i = 0; i < config_.sonar.count; ++i) {
    sonar_angles_.push_back(wrapAngle(deg2rad(config_.sonar.first_angle_deg + i * config_.sonar.spacing_deg)));
  }
  cos_max_incidence_ = std::cos(deg2rad(config_.sonar.max_incidence_deg));
  buildStatic();
}

World::~World() = default;

void World::buildStatic() {
  b2BodyDef def;
  def.type = b2_staticBody;
  walls_ = world_->CreateBody(&def);
  const float s = static_cast<float>(config_.field.size);
  const float t = static_cast<float>(config_.field.wall_thickness);
  b2PolygonShape wall;
  b2FixtureDef fd;
  fd.shape = &wall;
  fd.friction = 0.3f;
  // Four walls outside the [0, s] x [0, s] field, their inner faces on its border.
  wall.SetAsBox(s / 2 + t, t / 2, b2Vec2(s / 2, -t / 2), 0.0f);
  walls_->CreateFixture(&fd);
  wall.SetAsBox(s / 2 + t, t / 2, b2Vec2(s / 2, s + t / 2), 0.0f);
  walls_->CreateFixture(&fd);
  wall.SetAsBox(t / 2, s / 2 + t, b2Vec2(-t / 2, s / 2), 0.0f);
  walls_->CreateFixture(&fd);
  wall.SetAsBox(t / 2, s / 2 + t, b2Vec2(s + t / 2, s / 2), 0.0f);
  walls_->CreateFixture(&fd);
}

void World::destroyDynamicObjects() {
  for (b2Body** b : {&robot_, &target_, &obstacle_}) {
    if (*b) world_->DestroyBody(*b);
    *b = nullptr;
  }
}

void World::reset(const Scenario& scenario) {
  const std::string err = validateScenario(scenario, config_);
  if (!err.empty()) throw ScenarioError(err);
  destroyDynamicObjects();
  scenario_ = scenario;

  b2BodyDef def;
  def.type = b2_staticBody;
  def.position.Set(static_cast<float>(scenario.target_x), static_cast<float>(scenario.target_y));
  target_ = world_->CreateBody(&def);
  b2CircleShape target = detail::targetShape(config_);
  target_->CreateFixture(&target, 0.0f);

  if (scenario.obstacle.shape != Obstacle::Shape::None) {
    def.position.Set(static_cast<float>(scenario.obstacle.x), static_cast<float>(scenario.obstacle.y));
    def.angle = static_cast<float>(scenario.obstacle.theta);
    obstacle_ = world_->CreateBody(&def);
    const detail::ObstacleShape shape = detail::obstacleShape(scenario.obstacle);
    b2FixtureDef fd;
    fd.shape = shape.get(scenario.obstacle);
    fd.friction = 0.3f;
    obstacle_->CreateFixture(&fd);
  }

  b2BodyDef rdef;
  rdef.type = b2_dynamicBody;
  rdef.position.Set(static_cast<float>(scenario.robot.x), static_cast<float>(scenario.robot.y));
  rdef.angle = static_cast<float>(scenario.robot.theta);
  rdef.bullet = true;  // continuous collision: nothing passes through, whatever the speed
  robot_ = world_->CreateBody(&rdef);
  b2PolygonShape body = detail::robotShape(config_);
  b2FixtureDef rfd;
  rfd.shape = &body;
  rfd.density = static_cast<float>(config_.robot.mass / (config_.robot.width * config_.robot.length));
  rfd.friction = 0.3f;
  rfd.restitution = 0.0f;
  robot_->CreateFixture(&rfd);

  corners_.clear();
  edges_.clear();
  if (config_.sonar.corner_echo_range > 0.0) {
    const double f = config_.field.size;
    corners_ = {{0.0, 0.0}, {f, 0.0}, {0.0, f}, {f, f}};
  }
  if (config_.sonar.edge_echo_range > 0.0 && scenario.obstacle.shape == Obstacle::Shape::Box) {
    for (const auto& c : boxCorners(scenario.obstacle)) edges_.emplace_back(c[0], c[1]);
  }

  wheel_left_ = wheel_right_ = 0.0;
  steps_ = 0;
  physics_steps_ = 0;
  episode_start_ = time_;
  outcome_ = Outcome::None;
  period_ = StepResult();
}

void World::applyDrive(double dt) {
  const RobotConfig& rc = config_.robot;
  const b2Vec2 v = robot_->GetLinearVelocity();
  const double theta = robot_->GetAngle();
  const double fx = std::cos(theta), fy = std::sin(theta);
  const double v_forward = v.x * fx + v.y * fy;
  const double v_side = -v.x * fy + v.y * fx;
  const double m = robot_->GetMass();
  const double inertia = robot_->GetInertia();
  const double v_want = (wheel_left_ + wheel_right_) / 2.0;
  const double w_want = (wheel_right_ - wheel_left_) / rc.wheel_track;

  // Longitudinal: both wheels push, each up to its traction force. Sideways: tyre friction.
  const double j_forward = clampAbs(m * (v_want - v_forward), 2.0 * rc.max_traction_force * dt);
  const double j_side = clampAbs(-m * v_side, rc.lateral_friction * m * kGravity * dt);
  const double j_turn = clampAbs(inertia * (w_want - robot_->GetAngularVelocity()),
                                 rc.max_traction_force * rc.wheel_track * dt);
  robot_->ApplyLinearImpulseToCenter(
      b2Vec2(static_cast<float>(j_forward * fx - j_side * fy), static_cast<float>(j_forward * fy + j_side * fx)), true);
  robot_->ApplyAngularImpulse(static_cast<float>(j_turn), true);
}

void World::collectContacts() {
  for (b2ContactEdge* e = robot_->GetContactList(); e; e = e->next) {
    if (!e->contact->IsTouching()) continue;
    if (e->other == target_) period_.touched_target = true;
    else if (e->other == obstacle_) period_.touched_obstacle = true;
    else if (e->other == walls_) period_.touched_wall = true;
  }
}

void World::physicsStep(const WheelLevels& cmd) {
  if (!robot_) throw std::logic_error("World::physicsStep before reset()");
  if (!cmd.valid()) throw std::invalid_argument("wheel levels must be -1, 0 or +1");
  const double dt = config_.physics_dt;
  const double dv = config_.robot.max_wheel_accel * dt;
  wheel_left_ = approach(wheel_left_, cmd.left * config_.robot.wheel_speed, dv);
  wheel_right_ = approach(wheel_right_, cmd.right * config_.robot.wheel_speed, dv);
  applyDrive(dt);
  world_->Step(static_cast<float>(dt), config_.velocity_iterations, config_.position_iterations);
  time_ += dt;
  ++physics_steps_;
  collectContacts();
}

StepResult World::endControlPeriod() {
  ++steps_;
  StepResult r = period_;
  period_ = StepResult();
  if (outcome_ == Outcome::None) {
    if (r.touched_target) outcome_ = Outcome::Success;
    else if ((r.touched_obstacle || r.touched_wall) && config_.collision_ends_episode) outcome_ = Outcome::Collision;
    else if (steps_ >= config_.max_steps) outcome_ = Outcome::Timeout;
  }
  r.outcome = outcome_;
  return r;
}

StepResult World::step(const WheelLevels& cmd) {
  const int n = config_.physicsStepsPerControl();
  for (int i = 0; i < n; ++i) physicsStep(cmd);
  return endControlPeriod();
}

Pose2D World::robotPose() const {
  if (!robot_) return scenario_.robot;
  const b2Vec2 p = robot_->GetPosition();
  return Pose2D{p.x, p.y, wrapAngle(robot_->GetAngle())};
}

void World::robotVelocity(double& forward, double& yaw_rate) const {
  forward = yaw_rate = 0.0;
  if (!robot_) return;
  const b2Vec2 v = robot_->GetLinearVelocity();
  const double theta = robot_->GetAngle();
  forward = v.x * std::cos(theta) + v.y * std::sin(theta);
  yaw_rate = robot_->GetAngularVelocity();
}

void World::castSonar(int index, const Pose2D& robot, SonarReading& r) const {
  const SonarConfig& sc = config_.sonar;
  const double heading = robot.theta + sonar_angles_[index];
  r.index = index;
  r.angle = sonar_angles_[index];
  r.pose = Pose2D{robot.x + sc.ring_radius * std::cos(heading), robot.y + sc.ring_radius * std::sin(heading),
                  wrapAngle(heading)};
  double best = sc.max_range;
  Echo echo = Echo::None;
  const b2Vec2 origin(static_cast<float>(r.pose.x), static_cast<float>(r.pose.y));
  for (double offset : ray_offsets_) {
    const double a = heading + offset;
    const double dx = std::cos(a), dy = std::sin(a);
    const b2Vec2 end(static_cast<float>(r.pose.x + sc.max_range * dx), static_cast<float>(r.pose.y + sc.max_range * dy));
    NearestHit hit(robot_);
    world_->RayCast(&hit, origin, end);
    if (!hit.hit) continue;
    // Specular reflection: beyond max_incidence from the surface normal the echo misses the transducer.
    const double cos_incidence = -(dx * hit.normal.x + dy * hit.normal.y);
    if (cos_incidence < cos_max_incidence_) continue;
    const double d = static_cast<double>(hit.fraction) * sc.max_range;
    if (d < best) {
      best = d;
      echo = Echo::Face;
    }
  }
  // Corners and edges echo from any direction, when inside the cone, in line of sight and within their range.
  const double half_fov = deg2rad(sc.fov_deg) / 2;
  auto points = [&](const std::vector<std::pair<double, double>>& at, double range, Echo kind) {
    for (const auto& c : at) {
      const double cx = c.first - r.pose.x, cy = c.second - r.pose.y;
      const double d = std::hypot(cx, cy);
      if (d >= best || d > range || d < 1e-6) continue;
      if (std::fabs(wrapAngle(std::atan2(cy, cx) - heading)) > half_fov) continue;
      NearestHit hit(robot_);
      world_->RayCast(&hit, origin, b2Vec2(static_cast<float>(c.first), static_cast<float>(c.second)));
      if (hit.hit && hit.fraction * d < d - kCornerTolerance) continue;  // something else in front of it
      best = d;
      echo = kind;
    }
  };
  points(corners_, sc.corner_echo_range, Echo::Corner);
  points(edges_, sc.edge_echo_range, Echo::Edge);
  r.range = std::max(sc.min_range, best);
  r.echo = echo;
}

void World::sonarExact(std::vector<SonarReading>& out) const {
  out.resize(sonar_angles_.size());
  const Pose2D robot = robotPose();
  for (size_t i = 0; i < sonar_angles_.size(); ++i) castSonar(static_cast<int>(i), robot, out[i]);
}

void World::sonar(std::vector<SonarReading>& out) {
  sonarExact(out);
  const SonarConfig& sc = config_.sonar;
  if (sc.noise_stddev <= 0.0 && sc.dropout_prob <= 0.0) return;
  std::normal_distribution<double> gauss(0.0, sc.noise_stddev > 0 ? sc.noise_stddev : 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (SonarReading& r : out) {
    if (sc.dropout_prob > 0.0 && uniform(noise_rng_) < sc.dropout_prob) {
      r.range = sc.max_range;
      r.echo = Echo::None;
      continue;
    }
    if (sc.noise_stddev > 0.0 && r.range < sc.max_range) {
      r.range = std::min(sc.max_range, std::max(sc.min_range, r.range + gauss(noise_rng_)));
    }
  }
}

void World::sonarRanges(std::vector<double>& ranges) {
  thread_local std::vector<SonarReading> readings;
  sonar(readings);
  ranges.resize(readings.size());
  for (size_t i = 0; i < readings.size(); ++i) ranges[i] = readings[i].range;
}

void World::render(cv::Mat& image) {
  camera_.render(scenario_, robotPose(), image, config_.camera.noise_stddev > 0 ? &noise_rng_ : nullptr);
}

}  // namespace sim
}  // namespace yamabico_rl
