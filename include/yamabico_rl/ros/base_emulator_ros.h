#pragma once
/**
 * @file base_emulator_ros.h
 * @brief Node `yamabico_base_emulator`: the ROS face of base::BaseEmulator, a Yamabico base on a
 * pseudo-terminal (docs/PROTOCOL.md) driving the core simulator's robot in real time. It stands in
 * for the robot: `yamabico_base` connects to its symlink (parameter `link`, printed at start) as to
 * the real serial device.
 *
 * What the real robot offers beyond the serial link is published here from the simulated world:
 *  - `camera/image_raw` + `camera/camera_info`: the simulator's camera (rendered only when subscribed)
 *  - `ground_truth` (nav_msgs/Odometry, map frame), `world_markers`, `scenario` (latched), `episode`
 *    (yamabico_rl/EpisodeEvent, the reward source of q_policy)
 *  - tf map -> odom (publish_map_odom): from the ground truth and the driver's `odom`, a perfect
 *    localiser, so that rviz shows the field around the driver's odometry
 *  - `~motors` (yamabico_rl/WheelCommand, latched): the wheel levels the emulated motors apply,
 *    stamped when they changed (tests measure the watchdog with it)
 *  - `/diagnostics`: session, motors, watchdog, injected faults, the base's receive counters
 *
 * Services (std_srvs/SetBool): `~set_connected` (false: the pty and its symlink vanish, as an
 * unplugged adapter; true: a new pty behind the same symlink), `~set_silent` (a hung base),
 * `~set_faults` (the random faults of the faults/... parameters on or off). yamabico_rl/ResetRandom
 * `~reset_random` and yamabico_rl/SetScenario `~set_scenario` place a new episode.
 */
#include "yamabico_rl/ros/diagnostics.h"
#include <image_transport/image_transport.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "yamabico_rl/ResetRandom.h"
#include "yamabico_rl/SetScenario.h"
#include "yamabico_rl/base/emulator.h"

namespace yamabico_rl {

/** @brief Parameters of the node itself (the base's are base::EmulatorConfig, the world's sim::SimConfig). */
struct BaseEmulatorRosConfig {
  bool publish_camera = true;     //!< render and publish the camera image
  double camera_rate = 10.0;      //!< [Hz]
  double truth_rate = 10.0;       //!< [Hz] ground_truth
  bool publish_map_odom = true;   //!< tf map -> odom from the ground truth and the driver's odom
  bool start_connected = true;    //!< open the pty at start

  template <class V>
  void visit(V& v) {
    v("publish_camera", publish_camera, 0, 1, "publish the simulated camera image");
    v("camera_rate", camera_rate, 0.1, 1000.0, "[Hz] camera rate");
    v("truth_rate", truth_rate, 0.1, 1000.0, "[Hz] ground truth rate");
    v("publish_map_odom", publish_map_odom, 0, 1, "tf map -> odom from the ground truth");
    v("start_connected", start_connected, 0, 1, "open the pseudo-terminal at start");
  }
};

class BaseEmulatorRos {
 public:
  /** @brief Reads and checks every parameter (throws ParamError), opens the pty, starts the I/O thread. */
  BaseEmulatorRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  ~BaseEmulatorRos();

 private:
  void ioLoop();
  void onCameraTimer(const ros::WallTimerEvent&);
  void onTruthTimer(const ros::WallTimerEvent&);
  void onDriverOdom(const nav_msgs::Odometry::ConstPtr& msg);
  bool onSetConnected(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onSetSilent(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onSetFaults(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool onResetRandom(ResetRandom::Request& req, ResetRandom::Response& res);
  bool onSetScenario(SetScenario::Request& req, SetScenario::Response& res);
  void publishWorld();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  BaseEmulatorRosConfig cfg_;
  base::EmulatorConfig emu_cfg_;
  sim::SimConfig sim_cfg_;
  ros::NodeHandle nh_, nh_priv_;
  ros::Publisher truth_pub_, markers_pub_, episode_pub_, scenario_pub_, motors_pub_;
  image_transport::CameraPublisher camera_pub_;
  ros::Subscriber odom_sub_;
  ros::ServiceServer connected_srv_, silent_srv_, faults_srv_, reset_srv_, set_srv_;
  ros::WallTimer camera_timer_, truth_timer_;
  tf2_ros::TransformBroadcaster tf_;
  NodeDiagnostics diagnostics_;

  std::mutex mutex_;
  std::unique_ptr<base::BaseEmulator> emu_;
  std::thread io_thread_;
  std::atomic<bool> running_{true};
  cv::Mat image_;
};

}  // namespace yamabico_rl
