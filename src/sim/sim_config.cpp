#include "yamabico_rl/sim/sim_config.h"

#include <cmath>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace sim {

int SimConfig::physicsStepsPerControl() const {
  return std::max(1, static_cast<int>(std::lround(control_period / physics_dt)));
}

void SimConfig::check() {
  checkParams(*this);
  const double ratio = control_period / physics_dt;
  if (std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio) {
    throw ParamError("parameter 'control_period' (" + std::to_string(control_period) +
                     " s) must be a whole multiple of 'physics_dt' (" + std::to_string(physics_dt) + " s)");
  }
  if (robot.wheel_track > robot.width) {
    throw ParamError("parameter 'robot/wheel_track' must not exceed 'robot/width'");
  }
  if (scenarios.obstacle_min_size > scenarios.obstacle_max_size) {
    throw ParamError("parameter 'scenarios/obstacle_min_size' must not exceed 'scenarios/obstacle_max_size'");
  }
  if (scenarios.min_target_distance > scenarios.max_target_distance) {
    throw ParamError("parameter 'scenarios/min_target_distance' must not exceed 'scenarios/max_target_distance'");
  }
  if (sonar.min_range >= sonar.max_range) {
    throw ParamError("parameter 'sonar/min_range' must be below 'sonar/max_range'");
  }
  const double diag = std::hypot(robot.width, robot.length);
  if (field.size < diag + field.target_diameter) {
    throw ParamError("parameter 'field/size' is too small for the robot and the target");
  }
}

}  // namespace sim
}  // namespace yamabico_rl
