#pragma once
/**
 * @file sim_ros.h
 * @brief Node `yamabico_sim`: the ROS face of the core simulator (sim::World).
 *
 * Real-time mode: a wall-clock timer steps the physics at physics_dt and holds the latest wheel
 * command (stop when none came for cmd_timeout); sonar, odometry and camera are published at their
 * own rates. Lockstep mode: the node publishes /clock; each wheel command advances the world by
 * exactly one control period, then the sensors of the new state are published once. Nothing else
 * advances the clock (when no command comes for lockstep_kick seconds, the last sensors are
 * published again so a late subscriber can start the loop). At the end of an episode the episode
 * event comes first, then the terminal sensors, then (same stamp) the next episode's first sensors.
 * In real time with camera_rate equal to sensor_rate, one timer publishes sonar, odometry and the
 * camera image of one instant with one stamp (taken before rendering), so that the policy pairs
 * them by stamp and the camera stamp -> command latency is that of the graph alone.
 * Also a nodelet (yamabico_rl/YamabicoSimNodelet); images are published by shared pointer.
 * `~disable_motors` / `~enable_motors` (std_srvs/Trigger) pause the robot as on the real base: while
 * disabled every wheel command is applied as stop (lockstep still advances one period per command),
 * shown in /diagnostics and as "MOTORS OFF" on motors/marker.
 */
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "yamabico_rl/ResetRandom.h"
#include "yamabico_rl/SetScenario.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/ros/diagnostics.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

namespace yamabico_rl {

/** @brief Parameters of the node itself (the simulator's own are sim::SimConfig). */
struct SimRosConfig {
  bool lockstep = false;        //!< advance one control period per wheel command, publish /clock
  double sensor_rate = 10.0;    //!< [Hz] real-time mode: sonar, odometry and tf
  double camera_rate = 10.0;    //!< [Hz] real-time mode: camera image
  double cmd_timeout = 0.5;     //!< [s] real-time mode: wheels stop when no command came for this long
  double lockstep_kick = 1.0;   //!< [s] lockstep: republish the sensors when no command came for this long
  bool publish_camera = true;   //!< render and publish the camera image
  std::string scenario_file;    //!< scenarios to cycle through; empty: random scenarios
  bool auto_reset = true;       //!< start the next episode when one ends
  int max_episodes = 0;         //!< shut the node down after this many episodes (0: never)

  template <class V>
  void visit(V& v) {
    v("lockstep", lockstep, 0, 1, "advance one control period per command");
    v("sensor_rate", sensor_rate, 0.1, 1000.0, "[Hz] sonar/odometry rate (real-time)");
    v("camera_rate", camera_rate, 0.1, 1000.0, "[Hz] camera rate (real-time)");
    v("cmd_timeout", cmd_timeout, 0.01, 60.0, "[s] command watchdog (real-time)");
    v("lockstep_kick", lockstep_kick, 0.05, 60.0, "[s] republish period while idle (lockstep)");
    v("publish_camera", publish_camera, 0, 1, "publish the camera image");
    v("scenario_file", scenario_file, 0, 0, "scenario YAML file, empty for random");
    v("auto_reset", auto_reset, 0, 1, "start the next episode automatically");
    v("max_episodes", max_episodes, 0, 1e9, "stop after this many episodes (0 = never)");
  }
};

class SimRos {
 public:
  /** @brief Reads and checks every parameter; throws ParamError / ScenarioError with a clear message. */
  SimRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);

 private:
  void onWheelCommand(const WheelCommand::ConstPtr& msg);
  void onPhysicsTimer(const ros::WallTimerEvent&);
  void onSensorTimer(const ros::WallTimerEvent&);
  void onCameraTimer(const ros::WallTimerEvent&);
  void onKickTimer(const ros::WallTimerEvent&);
  /** Real time: camera and sonar at the same rate are published together, with one stamp. */
  bool sameRate() const;
  bool onResetRandom(ResetRandom::Request& req, ResetRandom::Response& res);
  bool onSetScenario(SetScenario::Request& req, SetScenario::Response& res);

  /** Handles the end of a control period: episode event and the next episode. */
  void finishPeriod(const sim::StepResult& r);
  void endEpisode(sim::Outcome outcome);
  void startEpisode(const sim::Scenario& s);
  sim::Scenario nextScenario();
  ros::Time stamp() const;
  void publishClock();
  void publishSensors(const ros::Time& t);
  void publishCamera(const ros::Time& t);
  void publishWorld();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  bool setMotors(bool enabled, std_srvs::Trigger::Response& res);

  SimRosConfig cfg_;
  sim::SimConfig sim_cfg_;
  std::unique_ptr<sim::World> world_;
  std::vector<sim::Scenario> scenarios_;
  size_t next_scenario_ = 0;

  ros::NodeHandle nh_, nh_priv_;
  ros::Subscriber cmd_sub_;
  ros::Publisher sonar_pub_, odom_pub_, truth_pub_, markers_pub_, episode_pub_, scenario_pub_, clock_pub_;
  std::vector<ros::Publisher> range_pubs_;
  image_transport::CameraPublisher camera_pub_;
  ros::ServiceServer reset_srv_, set_srv_, enable_srv_, disable_srv_;
  ros::Publisher motors_marker_pub_;
  bool motors_enabled_ = true;
  ros::WallTimer physics_timer_, sensor_timer_, camera_timer_, kick_timer_;
  tf2_ros::TransformBroadcaster tf_;
  NodeDiagnostics diagnostics_;

  sim::WheelLevels cmd_;
  ros::WallTime last_cmd_wall_;
  int physics_in_period_ = 0;
  uint32_t episode_ = 0;
  uint32_t successes_ = 0;
  uint64_t commands_ = 0, dropped_commands_ = 0;
  sim::Pose2D odom_origin_;
  std::vector<sim::SonarReading> sonar_;
};

}  // namespace yamabico_rl
