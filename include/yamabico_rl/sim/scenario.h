#pragma once
/**
 * @file scenario.h
 * @brief Scenario files (YAML), their validation, and the seeded random scenario generator.
 *
 * File format (map frame, metres, radians), a list of entries:
 * @code
 * - robot: [0.5, 0.5, 0.785]
 *   target: [2.3, 2.4]
 *   obstacle: {shape: box, x: 1.5, y: 1.5, size: [0.3, 0.4], theta: 0.2}
 * - robot: [0.6, 2.0, 0.0]
 *   target: [2.4, 1.0]
 *   obstacle: {shape: cylinder, x: 1.4, y: 1.5, diameter: 0.3}
 * @endcode
 * `obstacle` may be omitted or `{shape: none}`.
 */
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace sim {

/** @brief A scenario that is malformed, overlaps or leaves the field. */
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** @brief Parses one scenario entry; `where` names it in errors ("file.yaml: scenario 3"). */
Scenario scenarioFromYaml(const YAML::Node& node, const std::string& where);
/** @brief The YAML form of one scenario (the same format as files). */
YAML::Node scenarioToYaml(const Scenario& s);

/** @brief Loads and validates every scenario of a file; throws ScenarioError naming the bad one. */
std::vector<Scenario> loadScenarios(const std::string& path, const SimConfig& config);
/** @brief Writes scenarios to a file atomically in the same format. */
void saveScenarios(const std::string& path, const std::vector<Scenario>& scenarios);

/**
 * @brief Checks that every object lies inside the field and nothing overlaps (robot footprint,
 * target, obstacle, walls). Returns an empty string when valid, else what is wrong.
 */
std::string validateScenario(const Scenario& s, const SimConfig& config);

/** @brief True when the segment from the robot centre to the target centre passes through the obstacle. */
bool obstacleBetween(const Scenario& s, const SimConfig& config);

/** @brief True when the obstacle overlaps the corridor, the robot's width wide, from the robot centre
 *  to the near side of the target: driving straight at the target would run into it. */
bool obstacleInPath(const Scenario& s, const SimConfig& config);

/**
 * @brief Share (0..1) of the target's width that is in line of sight from the robot's start position:
 * 15 rays from the robot centre to points spread across the target's diameter, perpendicular to the
 * line of sight, and the share of them that the obstacle does not cut. 1 without an obstacle.
 */
double visibleShare(const Scenario& s, const SimConfig& config);

/** @brief How hard a scenario is, as `evaluate` and `scenarios --verbose` report it. */
enum class ScenarioKind {
  Clear = 0,           //!< the obstacle not between robot and target (obstacleBetween false)
  BetweenVisible = 1,  //!< between, part of the target in line of sight from the start (visibleShare > 0)
  BetweenHidden = 2,   //!< between, the whole target hidden from the start
};
constexpr int kNumScenarioKinds = 3;
ScenarioKind scenarioKind(const Scenario& s, const SimConfig& config);
/** @brief "clear", "between_visible", "between_hidden". */
const char* scenarioKindName(ScenarioKind k);

/**
 * @brief Seeded random scenarios: robot anywhere with any heading, target at a distance in
 * [min_target_distance, max_target_distance], obstacle a box or a cylinder of random size; a share
 * `between_share` of them has the obstacle in the way. With min_visible_share = 0 "in the way" means
 * on the straight line between robot and target (obstacleBetween()). With min_visible_share > 0 at
 * least that share of the target's width is in line of sight from the start (visibleShare()), so that
 * the robot sees the target once it turns towards it (the paper's Fig. 8: the target is seen first and
 * then "disappears gradually due to an obstacle"), and "in the way" means in the robot's path
 * (obstacleInPath()), at a start distance of at least 1 m.
 * Every scenario it returns passes validateScenario() with at least min_clearance between objects.
 */
class ScenarioGenerator {
 public:
  ScenarioGenerator(const SimConfig& config, uint64_t seed);
  /** @brief The next scenario of the sequence. */
  Scenario next();
  /** @brief A scenario with the robot at `distance` [m] from the target (clearance permitting),
   *  facing within `max_heading_error` [rad] of it; for curricula ("learning from easy missions"). */
  Scenario nextAtDistance(double distance, double max_heading_error);
  /** @brief The same with its own share of obstacles between robot and target. */
  Scenario nextAtDistance(double distance, double max_heading_error, double between_share);

 private:
  /** distance < 0: drawn from the configured range; heading within heading_bound of the target bearing. */
  Scenario generate(double distance, double heading_bound, bool between);
  Scenario sampleObstacle(Scenario s, bool between);
  SimConfig config_;
  std::mt19937_64 rng_;
};

}  // namespace sim
}  // namespace yamabico_rl
