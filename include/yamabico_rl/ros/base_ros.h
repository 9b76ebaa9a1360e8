#pragma once
/**
 * @file base_ros.h
 * @brief Node `yamabico_base`: the RS232C driver of the Yamabico's base (docs/PROTOCOL.md), the ROS
 * face of base::HostLink. On the robot it replaces the simulator for wheel commands, odometry and
 * sonar; everything downstream runs unchanged.
 *
 * Topics (relative; remap as needed):
 *  - in  `wheel_cmd` (yamabico_rl/WheelCommand): levels -1/0/+1 per wheel, sent as +-wheel_speed;
 *        other levels are dropped with a throttled warning (as the simulator does)
 *  - in  `cmd_vel` (geometry_msgs/Twist): teleop; each wheel's speed v -+ w * wheel_track / 2 is
 *        mapped to the nearest level
 *  - out `odom` (nav_msgs/Odometry, odom -> base_link) from the encoders, and the tf
 *        odom -> base_link when publish_tf (the odometry authority)
 *  - out `sonar` (yamabico_rl/SonarArray) and `sonar/range_<i>` (sensor_msgs/Range, frame sonar_<i>),
 *        exactly as the simulator publishes them (no echo: max_range; sensor fault: NaN)
 *  - out `/diagnostics`: link state, port, frames in/out, errors by kind, command age, base status,
 *        motors enabled or disabled
 *  - out `motors/marker` (visualization_msgs/Marker, latched): "MOTORS OFF" over base_link while disabled
 *
 * Services (private): `~disable_motors` (std_srvs/Trigger) stops the wheels at once and keeps them
 * stopped whatever wheel_cmd / cmd_vel say, and tells the base (MOTORS); `~enable_motors` lets the
 * next command drive again. `~motors_enabled` false starts with them disabled.
 *
 * Safety: a command watchdog sends stop when no command came for cmd_timeout; the motors stop when
 * the link is lost (the base's own watchdog, asked for in the handshake); on shutdown stop is sent
 * before the port closes. A vanished or silent device is reported and retried with bounded backoff.
 *
 * Threading: one I/O thread runs the link (reads, timers, reconnection) and publishes what it
 * decodes; command callbacks write their frame at once from the spinner thread. One mutex guards
 * the link.
 */
#include "yamabico_rl/ros/diagnostics.h"
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/base/host_link.h"
#include "yamabico_rl/base/odometry.h"

namespace yamabico_rl {

/** @brief Parameters of the node (config/base.yaml documents each). */
struct BaseRosConfig {
  base::HostLinkConfig link;
  double wheel_speed = 0.2;       //!< [m/s] wheel speed of level +-1 (the simulator's robot/wheel_speed)
  double wheel_track = 0.34;      //!< [m] distance between the wheels (odometry, cmd_vel)
  int ticks_per_metre = 0;        //!< encoder counts per metre; 0: the base's own (VERSION)
  bool publish_tf = true;         //!< publish odom -> base_link (this node is the odometry authority)
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  double sonar_first_angle_deg = -90.0;  //!< [deg] heading of sonar 0 (as the simulator's sonar/first_angle_deg)
  double sonar_spacing_deg = 30.0;       //!< [deg]
  double sonar_min_range = 0.0;          //!< [m]
  double sonar_max_range = 2.5;          //!< [m] published for "no echo"
  double sonar_fov_deg = 30.0;           //!< [deg] cone angle (sensor_msgs/Range field_of_view)
  double odom_rate_min = 5.0;            //!< [Hz] odometry slower than this is a diagnostics warning
  bool motors_enabled = true;            //!< motors enabled at start (false: ~enable_motors switches them on)

  template <class V>
  void visit(V& v) {
    link.visit(v);
    v("wheel_speed", wheel_speed, 0.001, 5.0, "[m/s] wheel speed of level +-1");
    v("wheel_track", wheel_track, 0.02, 2.0, "[m] distance between the wheels");
    v("ticks_per_metre", ticks_per_metre, 0, 100000000, "encoder counts per metre (0: the base's)");
    v("publish_tf", publish_tf, 0, 1, "publish odom -> base_link");
    v("odom_frame", odom_frame, 0, 0, "odometry frame");
    v("base_frame", base_frame, 0, 0, "robot frame");
    v("sonar/first_angle_deg", sonar_first_angle_deg, -360.0, 360.0, "[deg] heading of sonar 0");
    v("sonar/spacing_deg", sonar_spacing_deg, 1.0, 180.0, "[deg] angle between neighbouring sonars");
    v("sonar/min_range", sonar_min_range, 0.0, 10.0, "[m] minimum range");
    v("sonar/max_range", sonar_max_range, 0.05, 50.0, "[m] maximum range (no echo)");
    v("sonar/fov_deg", sonar_fov_deg, 0.0, 180.0, "[deg] cone angle");
    v("odom_rate_min", odom_rate_min, 0.0, 1000.0, "[Hz] lowest healthy odometry rate");
    v("motors_enabled", motors_enabled, 0, 1, "motors enabled at start (false: ~enable_motors switches them on)");
  }
  /** @brief Checks every field and their relations; throws ParamError naming the parameter. */
  void check();
};

/** @brief The nearest wheel level (-1, 0, +1) to a wheel speed [m/s] for level speed @p wheel_speed. */
int nearestLevel(double speed, double wheel_speed);

class BaseRos {
 public:
  /** @brief Reads and checks the parameters (throws ParamError), starts the I/O thread. */
  BaseRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  /** @brief Stops the I/O thread, sends stop, closes the port. */
  ~BaseRos();

 private:
  void onWheelCommand(const WheelCommand::ConstPtr& msg);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void command(int left, int right);
  void ioLoop();
  void onState(base::LinkState s, const std::string& reason);
  void onVersion(const base::Version& v);
  void onOdometry(const base::Odometry& o);
  void onSonar(const base::Sonar& s);
  void onBaseError(const base::Error& e);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  bool setMotors(bool enabled, std_srvs::Trigger::Response& res);

  BaseRosConfig cfg_;
  ros::NodeHandle nh_, nh_priv_;
  ros::Subscriber wheel_sub_, twist_sub_;
  ros::Publisher odom_pub_, sonar_pub_, motors_marker_pub_;
  ros::ServiceServer enable_srv_, disable_srv_;
  std::vector<ros::Publisher> range_pubs_;
  tf2_ros::TransformBroadcaster tf_;
  NodeDiagnostics diagnostics_;

  std::mutex mutex_;
  std::unique_ptr<base::HostLink> link_;
  base::DiffDriveOdometry odometry_;
  std::thread io_thread_;
  std::atomic<bool> running_{true};
  uint64_t odom_count_ = 0, sonar_count_ = 0, dropped_commands_ = 0, sonar_faults_ = 0;
  uint64_t odom_count_diag_ = 0;
  ros::WallTime last_diag_;
  std::string state_reason_;
};

}  // namespace yamabico_rl
