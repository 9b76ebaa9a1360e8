#include "yamabico_rl/sim/scenario.h"

#include <box2d/box2d.h>

#include <cmath>
#include <sstream>

#include "shapes.h"
#include "yamabico_rl/common/atomic_file.h"

namespace yamabico_rl {
namespace sim {
namespace {

std::vector<double> numbers(const YAML::Node& n, const std::string& key, size_t count, const std::string& where) {
  if (!n || !n.IsSequence() || n.size() != count) {
    throw ScenarioError(where + ": '" + key + "' must be a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> v;
  for (const auto& e : n) {
    try {
      v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      throw ScenarioError(where + ": '" + key + "' must be a list of " + std::to_string(count) + " numbers");
    }
    if (!std::isfinite(v.back())) throw ScenarioError(where + ": '" + key + "' holds a non-finite number");
  }
  return v;
}

double number(const YAML::Node& n, const std::string& key, const std::string& where, double fallback, bool required) {
  if (!n[key]) {
    if (required) throw ScenarioError(where + ": obstacle needs '" + key + "'");
    return fallback;
  }
  double v;
  try {
    v = n[key].as<double>();
  } catch (const YAML::Exception&) {
    throw ScenarioError(where + ": obstacle '" + key + "' must be a number");
  }
  if (!std::isfinite(v)) throw ScenarioError(where + ": obstacle '" + key + "' is not finite");
  return v;
}

/** Smallest gap [m] between any two objects of the scenario and between each and the walls; the
 *  robot-target gap is left out (the start distance governs it). */
double minGap(const Scenario& s, const SimConfig& c) {
  const b2PolygonShape robot = detail::robotShape(c);
  const b2CircleShape target = detail::targetShape(c);
  const b2Transform xr = detail::transform(s.robot.x, s.robot.y, s.robot.theta);
  const b2Transform xt = detail::transform(s.target_x, s.target_y, 0.0);
  double gap = std::min(detail::wallGap(robot, xr, c.field.size), detail::wallGap(target, xt, c.field.size));
  if (s.obstacle.shape != Obstacle::Shape::None) {
    const detail::ObstacleShape os = detail::obstacleShape(s.obstacle);
    const b2Transform xo = detail::transform(s.obstacle.x, s.obstacle.y, s.obstacle.theta);
    const b2Shape& o = *os.get(s.obstacle);
    gap = std::min(gap, detail::wallGap(o, xo, c.field.size));
    gap = std::min(gap, detail::shapeDistance(robot, xr, o, xo));
    gap = std::min(gap, detail::shapeDistance(target, xt, o, xo));
  }
  return gap;
}

}  // namespace

Scenario scenarioFromYaml(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) throw ScenarioError(where + ": expected a map with 'robot', 'target' and 'obstacle'");
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) throw ScenarioError(where + ": a key that is not a name (a list or a map as a key)");
    const std::string k = kv.first.as<std::string>();
    if (k != "robot" && k != "target" && k != "obstacle") throw ScenarioError(where + ": unknown key '" + k + "'");
  }
  Scenario s;
  const auto r = numbers(node["robot"], "robot", 3, where);
  s.robot = Pose2D{r[0], r[1], r[2]};
  const auto t = numbers(node["target"], "target", 2, where);
  s.target_x = t[0];
  s.target_y = t[1];
  const YAML::Node o = node["obstacle"];
  if (o && !o.IsNull()) {
    if (!o.IsMap()) throw ScenarioError(where + ": 'obstacle' must be a map");
    std::string shape;
    try {
      shape = o["shape"] ? o["shape"].as<std::string>() : "";
      s.obstacle.shape = parseShape(shape);
    } catch (const std::exception& e) {
      throw ScenarioError(where + ": " + (shape.empty() ? std::string("obstacle needs a 'shape'") : e.what()));
    }
    for (const auto& kv : o) {
      const std::string k = kv.first.as<std::string>();
      if (k != "shape" && k != "x" && k != "y" && k != "size" && k != "diameter" && k != "theta") {
        throw ScenarioError(where + ": unknown obstacle key '" + k + "'");
      }
    }
    if (s.obstacle.shape != Obstacle::Shape::None) {
      s.obstacle.x = number(o, "x", where, 0, true);
      s.obstacle.y = number(o, "y", where, 0, true);
      // A box has a size and a heading, a cylinder a diameter (its heading means nothing: 0, as it is written).
      const bool box = s.obstacle.shape == Obstacle::Shape::Box;
      if (o[box ? "diameter" : "size"]) {
        throw ScenarioError(where + ": a " + shape + " obstacle takes " + (box ? "'size: [w, h]'" : "'diameter'") +
                            ", not '" + (box ? "diameter" : "size") + "'");
      }
      s.obstacle.theta = box ? number(o, "theta", where, 0, false) : 0.0;
      if (box) {
        const auto size = numbers(o["size"], "obstacle size", 2, where);
        s.obstacle.width = size[0];
        s.obstacle.height = size[1];
      } else {
        s.obstacle.width = s.obstacle.height = number(o, "diameter", where, 0, true);
      }
      if (s.obstacle.width <= 0 || s.obstacle.height <= 0) throw ScenarioError(where + ": obstacle size must be positive");
    }
  }
  return s;
}

YAML::Node scenarioToYaml(const Scenario& s) {
  YAML::Node n;
  auto flow = [](std::initializer_list<double> v) {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double x : v) seq.push_back(x);
    seq.SetStyle(YAML::EmitterStyle::Flow);
    return seq;
  };
  n["robot"] = flow({s.robot.x, s.robot.y, s.robot.theta});
  n["target"] = flow({s.target_x, s.target_y});
  YAML::Node o;
  o["shape"] = shapeName(s.obstacle.shape);
  if (s.obstacle.shape != Obstacle::Shape::None) {
    o["x"] = s.obstacle.x;
    o["y"] = s.obstacle.y;
    if (s.obstacle.shape == Obstacle::Shape::Box) {
      o["size"] = flow({s.obstacle.width, s.obstacle.height});
      o["theta"] = s.obstacle.theta;
    } else {
      o["diameter"] = s.obstacle.width;
    }
  }
  o.SetStyle(YAML::EmitterStyle::Flow);
  n["obstacle"] = o;
  return n;
}

std::vector<Scenario> loadScenarios(const std::string& path, const SimConfig& config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("cannot read scenario file '" + path + "': " + e.what());
  }
  if (!root.IsSequence()) throw ScenarioError(path + ": expected a list of scenarios");
  std::vector<Scenario> out;
  for (size_t i = 0; i < root.size(); ++i) {
    const std::string where = path + ": scenario " + std::to_string(i);
    Scenario s;
    try {
      s = scenarioFromYaml(root[i], where);
    } catch (const YAML::Exception& e) {  // a conversion the checks above did not foresee
      throw ScenarioError(where + ": " + e.what());
    }
    const std::string err = validateScenario(s, config);
    if (!err.empty()) throw ScenarioError(where + ": " + err);
    out.push_back(s);
  }
  if (out.empty()) throw ScenarioError(path + ": holds no scenario");
  return out;
}

void saveScenarios(const std::string& path, const std::vector<Scenario>& scenarios) {
  YAML::Emitter em;
  em.SetDoublePrecision(6);
  em << YAML::BeginSeq;
  for (const Scenario& s : scenarios) em << scenarioToYaml(s);
  em << YAML::EndSeq;
  writeFileAtomically(path, std::string(em.c_str()) + "\n");
}

std::string validateScenario(const Scenario& s, const SimConfig& c) {
  const double values[] = {s.robot.x, s.robot.y, s.robot.theta, s.target_x, s.target_y,
                           s.obstacle.x, s.obstacle.y, s.obstacle.theta, s.obstacle.width, s.obstacle.height};
  for (double v : values) {
    if (!std::isfinite(v)) return "holds a non-finite number";
  }
  const b2PolygonShape robot = detail::robotShape(c);
  const b2CircleShape target = detail::targetShape(c);
  const b2Transform xr = detail::transform(s.robot.x, s.robot.y, s.robot.theta);
  const b2Transform xt = detail::transform(s.target_x, s.target_y, 0.0);
  std::ostringstream err;
  if (detail::wallGap(robot, xr, c.field.size) <= 0) err << "the robot is not inside the field";
  else if (detail::wallGap(target, xt, c.field.size) <= 0) err << "the target is not inside the field";
  else if (detail::shapeDistance(robot, xr, target, xt) <= 0) err << "the robot overlaps the target";
  if (err.tellp() == 0 && s.obstacle.shape != Obstacle::Shape::None) {
    if (s.obstacle.width <= 0 || s.obstacle.height <= 0) return "the obstacle has no size";
    const detail::ObstacleShape os = detail::obstacleShape(s.obstacle);
    const b2Transform xo = detail::transform(s.obstacle.x, s.obstacle.y, s.obstacle.theta);
    const b2Shape& o = *os.get(s.obstacle);
    if (detail::wallGap(o, xo, c.field.size) <= 0) err << "the obstacle is not inside the field";
    else if (detail::shapeDistance(robot, xr, o, xo) <= 0) err << "the robot overlaps the obstacle";
    else if (detail::shapeDistance(target, xt, o, xo) <= 0) err << "the target overlaps the obstacle";
  }
  return err.str();
}

bool obstacleBetween(const Scenario& s, const SimConfig&) {
  if (s.obstacle.shape == Obstacle::Shape::None) return false;
  const detail::ObstacleShape os = detail::obstacleShape(s.obstacle);
  b2RayCastInput in;
  in.p1.Set(static_cast<float>(s.robot.x), static_cast<float>(s.robot.y));
  in.p2.Set(static_cast<float>(s.target_x), static_cast<float>(s.target_y));
  in.maxFraction = 1.0f;
  b2RayCastOutput out;
  return os.get(s.obstacle)->RayCast(&out, in, detail::transform(s.obstacle.x, s.obstacle.y, s.obstacle.theta), 0);
}

bool obstacleInPath(const Scenario& s, const SimConfig& config) {
  if (s.obstacle.shape == Obstacle::Shape::None) return false;
  const double dx = s.target_x - s.robot.x, dy = s.target_y - s.robot.y;
  const double len = std::hypot(dx, dy) - config.field.target_diameter / 2;
  if (len <= 0.0) return false;
  b2PolygonShape corridor;  // from the robot centre to the target's near side, the robot's width wide
  corridor.SetAsBox(static_cast<float>(len / 2), static_cast<float>(config.robot.width / 2));
  const double a = std::atan2(dy, dx);
  const b2Transform xc = detail::transform(s.robot.x + std::cos(a) * len / 2, s.robot.y + std::sin(a) * len / 2, a);
  const detail::ObstacleShape os = detail::obstacleShape(s.obstacle);
  const b2Transform xo = detail::transform(s.obstacle.x, s.obstacle.y, s.obstacle.theta);
  return detail::shapeDistance(corridor, xc, *os.get(s.obstacle), xo) <= 0.0;
}

ScenarioKind scenarioKind(const Scenario& s, const SimConfig& config) {
  if (!obstacleBetween(s, config)) return ScenarioKind::Clear;
  return visibleShare(s, config) > 0.0 ? ScenarioKind::BetweenVisible : ScenarioKind::BetweenHidden;
}

const char* scenarioKindName(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::Clear: return "clear";
    case ScenarioKind::BetweenVisible: return "between_visible";
    case ScenarioKind::BetweenHidden: return "between_hidden";
  }
  return "?";
}

double visibleShare(const Scenario& s, const SimConfig& config) {
  if (s.obstacle.shape == Obstacle::Shape::None) return 1.0;
  const detail::ObstacleShape os = detail::obstacleShape(s.obstacle);
  const b2Transform xf = detail::transform(s.obstacle.x, s.obstacle.y, s.obstacle.theta);
  const double dx = s.target_x - s.robot.x, dy = s.target_y - s.robot.y;
  const double len = std::max(1e-9, std::hypot(dx, dy));
  const double px = -dy / len, py = dx / len;  // across the line of sight
  const double r = config.field.target_diameter / 2;
  constexpr int kRays = 15;
  int visible = 0;
  for (int k = 0; k < kRays; ++k) {
    const double off = r * (2.0 * k / (kRays - 1) - 1.0) * 0.98;  // just inside the silhouette
    b2RayCastInput in;
    in.p1.Set(static_cast<float>(s.robot.x), static_cast<float>(s.robot.y));
    in.p2.Set(static_cast<float>(s.target_x + off * px), static_cast<float>(s.target_y + off * py));
    in.maxFraction = 1.0f;
    b2RayCastOutput out;
    if (!os.get(s.obstacle)->RayCast(&out, in, xf, 0)) ++visible;
  }
  return double(visible) / kRays;
}

ScenarioGenerator::ScenarioGenerator(const SimConfig& config, uint64_t seed) : config_(config), rng_(seed) {}

Scenario ScenarioGenerator::sampleObstacle(Scenario s, bool between) {
  const ScenarioGenConfig& g = config_.scenarios;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng_); };
  Obstacle& o = s.obstacle;
  o.shape = u01(rng_) < g.cylinder_share ? Obstacle::Shape::Cylinder : Obstacle::Shape::Box;
  o.width = uniform(g.obstacle_min_size, g.obstacle_max_size);
  o.height = o.shape == Obstacle::Shape::Box ? uniform(g.obstacle_min_size, g.obstacle_max_size) : o.width;
  o.theta = o.shape == Obstacle::Shape::Box ? uniform(-M_PI, M_PI) : 0.0;
  if (between) {
    const double t = uniform(0.35, 0.65);
    const double dx = s.target_x - s.robot.x, dy = s.target_y - s.robot.y;
    const double len = std::hypot(dx, dy);
    // Through the centre line (the default); in the visible mode anywhere across the robot's path.
    const double side = g.min_visible_share > 0.0 ? uniform(-0.5, 0.5) * (config_.robot.width + std::min(o.width, o.height))
                                                  : uniform(-0.25, 0.25) * std::min(o.width, o.height);
    o.x = s.robot.x + t * dx - side * dy / len;
    o.y = s.robot.y + t * dy + side * dx / len;
  } else {
    o.x = uniform(0.0, config_.field.size);
    o.y = uniform(0.0, config_.field.size);
  }
  return s;
}

Scenario ScenarioGenerator::next() {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bool between = u01(rng_) < config_.scenarios.between_share;
  return generate(-1.0, M_PI, between);
}

Scenario ScenarioGenerator::nextAtDistance(double distance, double max_heading_error) {
  return nextAtDistance(distance, max_heading_error, config_.scenarios.between_share);
}

Scenario ScenarioGenerator::nextAtDistance(double distance, double max_heading_error, double between_share) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bool between = u01(rng_) < between_share;
  return generate(distance, std::fabs(max_heading_error), between);
}

Scenario ScenarioGenerator::generate(double distance, double heading_bound, bool between) {
  const ScenarioGenConfig& g = config_.scenarios;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng_); };
  const double r_target = config_.field.target_diameter / 2;
  const double size = config_.field.size;
  // Visible mode: "in the way" means in the robot's path (obstacleInPath), the distance of such a
  // scenario is drawn where an obstacle fits between the two, and a start from which the target
  // cannot be seen well enough is redrawn with the same kind (in the way or not).
  const bool visible_mode = g.min_visible_share > 0.0;
  const double between_min_d = std::max(g.min_target_distance, 1.0);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    Scenario s;
    s.target_x = uniform(r_target + g.min_clearance, size - r_target - g.min_clearance);
    s.target_y = uniform(r_target + g.min_clearance, size - r_target - g.min_clearance);
    const bool far_between = visible_mode && between && distance < 0.0 && g.max_target_distance > between_min_d;
    const double d = distance >= 0.0 ? distance
                     : far_between   ? uniform(between_min_d, g.max_target_distance)
                                     : uniform(g.min_target_distance, g.max_target_distance);
    const double bearing = uniform(-M_PI, M_PI);
    s.robot.x = s.target_x + d * std::cos(bearing);
    s.robot.y = s.target_y + d * std::sin(bearing);
    const double to_target = std::atan2(s.target_y - s.robot.y, s.target_x - s.robot.x);
    s.robot.theta = wrapAngle(to_target + uniform(-heading_bound, heading_bound));
    // An obstacle only fits between robot and target when they are far enough apart.
    const bool want_between = between && d > 0.9;
    s = sampleObstacle(s, want_between);
    if (minGap(s, config_) < g.min_clearance) continue;
    if (!visible_mode) {
      if (obstacleBetween(s, config_) != want_between) continue;
    } else {
      if (obstacleInPath(s, config_) != want_between) continue;
      if (visibleShare(s, config_) < g.min_visible_share) continue;
    }
    if (!validateScenario(s, config_).empty()) continue;
    return s;
  }
  throw ScenarioError("could not place a scenario with the configured sizes and clearances");
}

}  // namespace sim
}  // namespace yamabico_rl
