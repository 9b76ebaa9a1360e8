#pragma once
/**
 * @file world.h
 * @brief The Box2D Yamabico world: walled field, robot with power wheeled steering, target, obstacle,
 * sonar ring and camera. ROS-free; one World is one simulated robot.
 *
 * Drive model: each wheel's speed follows its commanded level (level * wheel_speed) with bounded
 * acceleration. A traction model turns the two wheel speeds into the body's wanted forward speed
 * v = (vl + vr) / 2 and yaw rate w = (vr - vl) / wheel_track and applies, each physics step, the
 * impulses that bring the body there, bounded by the wheels' traction force (longitudinal) and by
 * friction (sideways), so the robot neither slides sideways nor pushes through anything: contacts are
 * resolved by Box2D against static walls, target and obstacle.
 *
 * Sonar model (Kuc and Siegel 1987; Bozma and Kuc 1991): a transducer hears three kinds of reflector.
 *  - Faces (the walls, a box's sides, the cylinders' curved surfaces): each cone is sampled by `rays`
 *    rays; a ray echoes from the first surface it meets only when it meets it within max_incidence_deg
 *    of the surface normal (specular reflection beyond: the echo misses the transducer).
 *  - Concave corners (the field's four, where two walls meet facing the robot): a corner returns a pulse
 *    towards where it came from whatever the direction inside it (a retro-reflector), as strongly as a
 *    normal face; heard when it is inside the cone, in line of sight, within corner_echo_range.
 *  - Convex edges (the four vertical edges of a box): an edge diffracts a pulse back from any direction
 *    around it, weakly (about 0.4 of a normal face's amplitude); heard when it is inside the cone, in
 *    line of sight, within edge_echo_range (shorter: a threshold set by a face at max_range hears an
 *    echo of relative strength s out to s x max_range).
 * A reading is the range of the nearest echo of any kind (a range-finding sonar reports the first echo
 * that crosses its threshold), and names its kind (SonarReading::echo).
 */
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "yamabico_rl/sim/camera_model.h"
#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sim/types.h"

class b2World;
class b2Body;
class b2Fixture;

namespace yamabico_rl {
namespace sim {

/** @brief What a sonar reading echoed from. */
enum class Echo { None, Face, Corner, Edge };
/** @brief "none", "face", "corner", "edge". */
const char* echoName(Echo e);

/** @brief One sonar's reading. */
struct SonarReading {
  int index = 0;        //!< 0..count-1
  double angle = 0.0;   //!< [rad] heading relative to the robot heading
  double range = 0.0;   //!< [m] from the sonar's own pose to the nearest echo; max_range without echo
  Pose2D pose;          //!< sonar pose in the map frame
  Echo echo = Echo::None;  //!< the reflector of the nearest echo (None: no echo, or a lost reading)
};

/** @brief What one control period did. */
struct StepResult {
  Outcome outcome = Outcome::None;  //!< None while the episode goes on
  bool touched_target = false;
  bool touched_obstacle = false;
  bool touched_wall = false;
};

class World {
 public:
  /** @brief Checks the config (throws ParamError) and builds the field; call reset() before stepping. */
  explicit World(const SimConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /** @brief Places robot (at rest), target and obstacle; throws ScenarioError when invalid. */
  void reset(const Scenario& scenario);

  /**
   * @brief Holds `cmd` for one control period (physicsStepsPerControl() physics steps), then
   * evaluates the episode: success on touching the target, collision on touching obstacle or wall
   * (when collision_ends_episode), timeout at max_steps. Invalid levels throw std::invalid_argument.
   */
  StepResult step(const WheelLevels& cmd);

  /** @brief One physics step with `cmd` (real-time mode); contacts accumulate until endControlPeriod(). */
  void physicsStep(const WheelLevels& cmd);
  /** @brief Ends a control period started by physicsStep() calls: counts a step, evaluates the outcome. */
  StepResult endControlPeriod();

  /** @brief Sonar readings of the whole ring at the current pose (noise from the world's seeded rng). */
  void sonar(std::vector<SonarReading>& out);
  /** @brief Ranges only [m], sonar order. */
  void sonarRanges(std::vector<double>& ranges);
  /** @brief Noise-free reading regardless of the configured noise. */
  void sonarExact(std::vector<SonarReading>& out) const;
  /** @brief Renders the camera image (CV_8UC3 BGR). */
  void render(cv::Mat& image);

  Pose2D robotPose() const;
  /** @brief Body velocity: forward speed [m/s] and yaw rate [rad/s]. */
  void robotVelocity(double& forward, double& yaw_rate) const;
  /** @brief Current wheel speeds [m/s] (after the acceleration bound). */
  void wheelSpeeds(double& left, double& right) const { left = wheel_left_; right = wheel_right_; }

  const Scenario& scenario() const { return scenario_; }
  const SimConfig& config() const { return config_; }
  const CameraModel& camera() const { return camera_; }
  /** @brief Control periods done in this episode. */
  int steps() const { return steps_; }
  /** @brief Simulated time since the world was built [s]. */
  double time() const { return time_; }
  /** @brief Simulated time since the last reset [s]. */
  double episodeTime() const { return time_ - episode_start_; }
  Outcome outcome() const { return outcome_; }
  /** @brief Reseeds the sensor-noise generator. */
  void seedNoise(uint64_t seed) { noise_rng_.seed(seed); }

 private:
  void buildStatic();
  void destroyDynamicObjects();
  void applyDrive(double dt);
  void collectContacts();
  void castSonar(int index, const Pose2D& robot, SonarReading& r) const;

  SimConfig config_;
  CameraModel camera_;
  std::unique_ptr<b2World> world_;
  b2Body* walls_ = nullptr;
  b2Body* robot_ = nullptr;
  b2Body* target_ = nullptr;
  b2Body* obstacle_ = nullptr;
  Scenario scenario_;
  double wheel_left_ = 0.0, wheel_right_ = 0.0;
  int steps_ = 0;
  int physics_steps_ = 0;
  double time_ = 0.0;
  double episode_start_ = 0.0;
  Outcome outcome_ = Outcome::None;
  StepResult period_;
  std::vector<double> ray_offsets_;   //!< [rad] ray directions within a cone
  std::vector<double> sonar_angles_;  //!< [rad] sonar headings in the robot frame
  double cos_max_incidence_ = 1.0;
  std::vector<std::pair<double, double>> corners_;  //!< [m] the field's corners (concave)
  std::vector<std::pair<double, double>> edges_;    //!< [m] the box obstacle's vertical edges (convex)
  std::mt19937_64 noise_rng_;
};

}  // namespace sim
}  // namespace yamabico_rl
