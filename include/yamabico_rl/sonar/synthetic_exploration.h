#pragma once
/**
 * @file synthetic_exploration.h
 * @brief Exploration-like sonar data without the simulator, for tests, benchmarks and development.
 *
 * A stand-in for `./yamabico explore`: a disc robot wanders with random held wheel commands in the
 * walled 3 m x 3 m field with a target cylinder and one box or cylinder obstacle (a new random
 * layout every few hundred steps), and a 7-ray cone per front sonar is cast against walls and
 * objects. An echo needs an incidence within max_incidence of the surface normal (specular
 * reflection beyond, as the paper describes), no echo reads max_range. It is a simple geometric
 * model, not the project's simulator: use real exploration data for the shipped map.
 */
#include <cstdint>

#include "yamabico_rl/sonar/kohonen_map.h"

namespace yamabico_rl {
namespace sonar {

/** @brief The synthetic world and robot. */
struct SyntheticExplorationConfig {
  double field = 3.0;            //!< [m] side of the square field
  double robot_radius = 0.20;    //!< [m] collision disc of the robot
  double ring_radius = 0.20;     //!< [m] transducer distance from the robot centre
  double max_range = 2.50;       //!< [m] no echo reads this
  double fov_deg = 30.0;         //!< [deg] cone angle of one sonar
  int rays = 7;                  //!< rays per cone
  double max_incidence_deg = 20; //!< [deg] beyond this a ray is reflected away
  double wheel_speed = 0.20;     //!< [m/s] at level +1
  double wheel_track = 0.34;     //!< [m]
  double control_period = 0.20;  //!< [s] one step
  int steps_per_layout = 300;    //!< steps before a new random layout
  double noise_stddev = 0.0;     //!< [m] Gaussian noise on readings
};

/**
 * @brief Ranges [m] of the 7 front sonars (sonar 0 at -90 deg first) over @p steps steps.
 * Deterministic for a given seed.
 */
SampleMatrix syntheticExploration(std::uint64_t steps, std::uint64_t seed,
                                  const SyntheticExplorationConfig& config = {});

}  // namespace sonar
}  // namespace yamabico_rl
