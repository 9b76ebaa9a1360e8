#include "yamabico_rl/sim/types.h"

#include <stdexcept>

namespace yamabico_rl {
namespace sim {

const char* shapeName(Obstacle::Shape s) {
  switch (s) {
    case Obstacle::Shape::Box: return "box";
    case Obstacle::Shape::Cylinder: return "cylinder";
    case Obstacle::Shape::None: break;
  }
  return "none";
}

Obstacle::Shape parseShape(const std::string& name) {
  if (name == "box") return Obstacle::Shape::Box;
  if (name == "cylinder") return Obstacle::Shape::Cylinder;
  if (name == "none" || name.empty()) return Obstacle::Shape::None;
  throw std::invalid_argument("unknown obstacle shape '" + name + "' (expected box, cylinder or none)");
}

std::array<std::array<double, 2>, 4> boxCorners(const Obstacle& b) {
  const double c = std::cos(b.theta), sn = std::sin(b.theta);
  const double hx = 0.5 * b.width, hy = 0.5 * b.height;
  const double lx[4] = {-hx, hx, hx, -hx}, ly[4] = {-hy, -hy, hy, hy};
  std::array<std::array<double, 2>, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = {b.x + c * lx[i] - sn * ly[i], b.y + sn * lx[i] + c * ly[i]};
  return out;
}

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::Success: return "success";
    case Outcome::Collision: return "collision";
    case Outcome::Timeout: return "timeout";
    case Outcome::Reset: return "reset";
    case Outcome::None: break;
  }
  return "running";
}

}  // namespace sim
}  // namespace yamabico_rl
