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
