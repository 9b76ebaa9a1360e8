#pragma once
/**
 * @file types.h
 * @brief Plain geometric types of the simulator, in the map frame: origin at the field's lower-left
 * corner, x right, y up, metres and radians (REP-103).
 */
#include <array>
#include <cmath>
#include <string>

namespace yamabico_rl {
namespace sim {

/** @brief A planar pose: position [m] and heading [rad], counter-clockwise from the x axis. */
struct Pose2D {
  double x = 0.0;      //!< [m]
  double y = 0.0;      //!< [m]
  double theta = 0.0;  //!< [rad]
  bool operator==(const Pose2D& o) const { return x == o.x && y == o.y && theta == o.theta; }
};

/** @brief Wraps an angle to (-pi, pi]. */
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

inline double deg2rad(double d) { return d * M_PI / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / M_PI; }

/** @brief Motor levels of the two wheels: -1 backward, 0 stop, +1 forward. */
struct WheelLevels {
  int left = 0;
  int right = 0;
  bool operator==(const WheelLevels& o) const { return left == o.left && right == o.right; }
  /** @brief True when both levels are in {-1, 0, +1}. */
  bool valid() const { return left >= -1 && left <= 1 && right >= -1 && right <= 1; }
};

/** @brief The one obstacle of a scenario. */
struct Obstacle {
  enum class Shape { None, Box, Cylinder };
  Shape shape = Shape::None;
  double x = 0.0;       //!< [m] centre
  double y = 0.0;       //!< [m] centre
  double theta = 0.0;   //!< [rad] orientation (boxes)
  double width = 0.0;   //!< [m] box size along its own x axis; cylinder diameter
  double height = 0.0;  //!< [m] box size along its own y axis; cylinder: equal to width
  bool operator==(const Obstacle& o) const {
    return shape == o.shape && x == o.x && y == o.y && theta == o.theta && width == o.width && height == o.height;
  }
};

/** @brief The four corners of a box's footprint, counter-clockwise, [m] (x, y) in the map frame. */
std::array<std::array<double, 2>, 4> boxCorners(const Obstacle& box);

/** @brief "box", "cylinder", "none". */
const char* shapeName(Obstacle::Shape s);
/** @brief Parses a shape name; throws std::invalid_argument on anything else. */
Obstacle::Shape parseShape(const std::string& name);

/** @brief Where robot, target and obstacle stand at the start of an episode. */
struct Scenario {
  Pose2D robot;
  double target_x = 0.0;  //!< [m] centre of the target cylinder
  double target_y = 0.0;  //!< [m]
  Obstacle obstacle;
  /** @brief Exactly the same placement (every field equal). */
  bool operator==(const Scenario& o) const {
    return robot == o.robot && target_x == o.target_x && target_y == o.target_y && obstacle == o.obstacle;
  }
};

/** @brief How an episode ended. */
enum class Outcome { None = -1, Success = 0, Collision = 1, Timeout = 2, Reset = 3 };
/** @brief "success", "collision", "timeout", "reset" ("running" for None). */
const char* outcomeName(Outcome o);

}  // namespace sim
}  // namespace yamabico_rl
