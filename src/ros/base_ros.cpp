#include "yamabico_rl/ros/base_ros.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Range.h>

#include <cmath>
#include <limits>

#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/common/params.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/ros/yaw.h"

namespace yamabico_rl {
namespace {

std::string flagNames(uint16_t f) {
  static const char* names[] = {"MOTORS_ON",   "WATCHDOG",    "ESTOP",        "SONAR_FAULT",    "MOTOR_FAULT",
                                "BATTERY_LOW", "HOST_SESSION", "BUMPER", "MOTORS_DISABLED"};
  std::string s;
  for (int i = 0; i < 9; ++i) {
    if (f & (1 << i)) s += (s.empty() ? "" : " ") + std::string(names[i]);
  }
  return s.empty() ? "none" : s;
}

}  // namespace

void BaseRosConfig::check() {
  checkParams(*this);
  link.check();
  if (wheel_speed * 1000.0 > 32767.0) throw ParamError("parameter 'wheel_speed' exceeds 32.767 m/s");
  if (odom_frame.empty() || base_frame.empty() || odom_frame == base_frame) {
    throw ParamError("parameters 'odom_frame' and 'base_frame' must be two different, non-empty frame ids");
  }
  if (sonar_min_range >= sonar_max_range) throw ParamError("parameter 'sonar/min_range' must be below 'sonar/max_range'");
}

int nearestLevel(double speed, double wheel_speed) {
  if (!std::isfinite(speed)) return 0;
  if (speed > 0.5 * wheel_speed) return 1;
  if (speed < -0.5 * wheel_speed) return -1;
  return 0;
}

BaseRos::BaseRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), diagnostics_(nh, nh_priv, "yamabico_base") {
  ros_params::load(nh_priv_, cfg_);
  cfg_.check();
  odometry_.setGeometry(cfg_.ticks_per_metre > 0 ? cfg_.ticks_per_metre : 10000.0, cfg_.wheel_track);

  odom_pub_ = nh_.advertise<nav_msgs::Odometry>(names::kOdom, 10);
  sonar_pub_ = nh_.advertise<SonarArray>(names::kSonar, 10);
  wheel_sub_ = nh_.subscribe(names::kWheelCmd, 10, &BaseRos::onWheelCommand, this, ros::TransportHints().tcpNoDelay());
  twist_sub_ = nh_.subscribe("cmd_vel", 10, &BaseRos::onCmdVel, this, ros::TransportHints().tcpNoDelay());

  diagnostics_.updater().setHardwareID("yamabico_base " + cfg_.link.port);
  diagnostics_.updater().add("serial link", this, &BaseRos::diagnose);
  last_diag_ = ros::WallTime::now();

  base::HostLink::Callbacks cb;
  cb.on_state = [this](base::LinkState s, const std::string& r) { onState(s, r); };
  cb.on_version = [this](const base::Version& v) { onVersion(v); };
  cb.on_odometry = [this](const base::Odometry& o, base::HostLink::Clock::time_point) { onOdometry(o); };
  cb.on_sonar = [this](const base::Sonar& s, base::HostLink::Clock::time_point) { onSonar(s); };
  cb.on_error = [this](const base::Error& e) { onBaseError(e); };
  cb.on_open_failed = [this](const std::string& err, long long failures) {
    // the first failure in a row at once (a missing device, a wrong ~port, no permission), then a
    // reminder every 10 s while it lasts; /diagnostics has it too
    if (failures == 1) {
      ROS_ERROR("yamabico_base: %s; retrying with back-off (~port is '%s')", err.c_str(), cfg_.link.port.c_str());
    } else {
      ROS_WARN_THROTTLE(10.0, "yamabico_base: %s (%lld attempts so far)", err.c_str(), failures);
    }
  };
  link_ = std::make_unique<base::HostLink>(cfg_.link, cb);
  link_->setMotorsEnabled(cfg_.motors_enabled, base::HostLink::Clock::now());
  motors_marker_pub_ = nh_.advertise<visualization_msgs::Marker>(names::kMotorsMarker, 1, true);
  motors_marker_pub_.publish(motorsMarker(cfg_.motors_enabled, cfg_.base_frame, ros::Time::now()));
  enable_srv_ = nh_priv_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      names::kEnableMotors, [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) { return setMotors(true, res); });
  disable_srv_ = nh_priv_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      names::kDisableMotors, [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) { return setMotors(false, res); });
  if (!cfg_.motors_enabled) ROS_WARN("yamabico_base: motors disabled (~motors_enabled false); ~enable_motors switches them on");
  ROS_INFO("yamabico_base: port %s at %d baud (8N1), command watchdog %.2f s, base watchdog %.2f s", cfg_.link.port.c_str(),
           cfg_.link.baud, cfg_.link.cmd_timeout, cfg_.link.base_watchdog);
  io_thread_ = std::thread(&BaseRos::ioLoop, this);
}

BaseRos::~BaseRos() {
  running_ = false;
  if (io_thread_.joinable()) io_thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  link_->shutdown();  // sends stop, closes the port
  ROS_INFO("yamabico_base: stop sent, port closed");
}

void BaseRos::ioLoop() {
  while (running_) {
    double wait;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      wait = link_->process(base::HostLink::Clock::now());
    }
    // Only this thread opens and closes the port, so waiting on it needs no lock.
    link_->waitInput(std::min(wait, 0.05));
  }
}

void BaseRos::command(int left, int right) {
  base::WheelCmd c;
  c.left_mm_s = static_cast<int16_t>(std::lround(left * cfg_.wheel_speed * 1000.0));
  c.right_mm_s = static_cast<int16_t>(std::lround(right * cfg_.wheel_speed * 1000.0));
  std::lock_guard<std::mutex> lock(mutex_);
  link_->setCommand(c, base::HostLink::Clock::now());
}

void BaseRos::onWheelCommand(const WheelCommand::ConstPtr& msg) {
  if (msg->left < -1 || msg->left > 1 || msg->right < -1 || msg->right > 1) {
    ++dropped_commands_;
    ROS_WARN_THROTTLE(1.0, "yamabico_base: dropped wheel command (%d, %d): levels must be -1, 0 or +1", msg->left,
                      msg->right);
    return;
  }
  command(msg->left, msg->right);
}

void BaseRos::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  const double v = msg->linear.x, w = msg->angular.z;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    ++dropped_commands_;
    ROS_WARN_THROTTLE(1.0, "yamabico_base: dropped cmd_vel with a non-finite value");
    return;
  }
  const double half = 0.5 * w * cfg_.wheel_track;
  command(nearestLevel(v - half, cfg_.wheel_speed), nearestLevel(v + half, cfg_.wheel_speed));
}

void BaseRos::onState(base::LinkState s, const std::string& reason) {
  state_reason_ = reason;
  if (s == base::LinkState::kConnected) {
    ROS_INFO("yamabico_base: connected to %s (%s)", cfg_.link.port.c_str(), reason.c_str());
  } else if (s == base::LinkState::kHandshaking) {
    ROS_INFO("yamabico_base: handshaking on %s (%s)", cfg_.link.port.c_str(), reason.c_str());
  } else {
    ROS_WARN("yamabico_base: link %s: %s; retrying", base::linkStateName(s), reason.c_str());
  }
}

void BaseRos::onVersion(const base::Version& v) {
  if (cfg_.ticks_per_metre == 0) {
    if (v.ticks_per_metre == 0) {
      ROS_ERROR_THROTTLE(10.0, "yamabico_base: the base reports 0 ticks per metre; set ~ticks_per_metre");
    } else {
      odometry_.setGeometry(v.ticks_per_metre, cfg_.wheel_track);
    }
  }
  odometry_.rebase();  // a new session: the base may have restarted
  if (v.max_wheel_speed_mm_s > 0 && cfg_.wheel_speed * 1000.0 > v.max_wheel_speed_mm_s) {
    ROS_ERROR("yamabico_base: wheel_speed %.3f m/s exceeds the base's maximum %.3f m/s: commands are clamped",
              cfg_.wheel_speed, v.max_wheel_speed_mm_s / 1000.0);
  }
  if (v.sonar_count == 0 || v.sonar_count > base::kMaxSonars) {
    ROS_ERROR("yamabico_base: the base reports %d sonars", v.sonar_count);
  }
  while (range_pubs_.size() < v.sonar_count) {
    range_pubs_.push_back(nh_.advertise<sensor_msgs::Range>(names::kSonarRangePrefix + std::to_string(range_pubs_.size()), 10));
  }
}

void BaseRos::onOdometry(const base::Odometry& o) {
  odometry_.update(o.left_ticks, o.right_ticks);
  ++odom_count_;
  double v, w;
  odometry_.bodyVelocity(o.left_mm_s / 1000.0, o.right_mm_s / 1000.0, v, w);
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time::now();
  odom.header.frame_id = cfg_.odom_frame;
  odom.child_frame_id = cfg_.base_frame;
  odom.pose.pose.position.x = odometry_.x();
  odom.pose.pose.position.y = odometry_.y();
  odom.pose.pose.orientation = yawQuaternion(odometry_.theta());
  odom.twist.twist.linear.x = v;
  odom.twist.twist.angular.z = w;
  odom_pub_.publish(odom);
  if (cfg_.publish_tf) {
    geometry_msgs::TransformStamped t;
    t.header = odom.header;
    t.child_frame_id = cfg_.base_frame;
    t.transform.translation.x = odometry_.x();
    t.transform.translation.y = odometry_.y();
    t.transform.rotation = odom.pose.pose.orientation;
    tf_.sendTransform(t);
  }
}

void BaseRos::onSonar(const base::Sonar& s) {
  ++sonar_count_;
  const ros::Time t = ros::Time::now();
  SonarArray arr;
  arr.header.stamp = t;
  arr.header.frame_id = cfg_.base_frame;
  arr.min_range = static_cast<float>(cfg_.sonar_min_range);
  arr.max_range = static_cast<float>(cfg_.sonar_max_range);
  arr.field_of_view = static_cast<float>(cfg_.sonar_fov_deg * M_PI / 180.0);
  for (size_t i = 0; i < s.count; ++i) {
    float r;
    if (s.range_mm[i] == base::Sonar::kNoEcho) {
      r = arr.max_range;
    } else if (s.range_mm[i] == base::Sonar::kFault) {
      r = std::numeric_limits<float>::quiet_NaN();
      ++sonar_faults_;
    } else {
      r = std::min(std::max(s.range_mm[i] / 1000.0f, arr.min_range), arr.max_range);
    }
    const double angle = (cfg_.sonar_first_angle_deg + cfg_.sonar_spacing_deg * static_cast<double>(i)) * M_PI / 180.0;
    arr.ranges.push_back(r);
    arr.angles.push_back(static_cast<float>(std::remainder(angle, 2 * M_PI)));
    if (i >= range_pubs_.size() || range_pubs_[i].getNumSubscribers() == 0) continue;
    sensor_msgs::Range range;
    range.header.stamp = t;
    range.header.frame_id = names::kSonarFramePrefix + std::to_string(i);
    range.radiation_type = sensor_msgs::Range::ULTRASOUND;
    range.field_of_view = arr.field_of_view;
    range.min_range = arr.min_range;
    range.max_range = arr.max_range;
    range.range = r;
    range_pubs_[i].publish(range);
  }
  sonar_pub_.publish(arr);
}

bool BaseRos::setMotors(bool enabled, std_srvs::Trigger::Response& res) {
  bool lacks;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    link_->setMotorsEnabled(enabled, base::HostLink::Clock::now());
    lacks = link_->baseLacksMotors();
  }
  motors_marker_pub_.publish(motorsMarker(enabled, cfg_.base_frame, ros::Time::now()));
  res.success = true;
  res.message = enabled ? "motors enabled: the next wheel command drives"
                        : std::string("motors disabled: wheels stopped until ~enable_motors") +
                              (lacks ? " (the base does not know MOTORS: held by stop commands)" : "");
  if (enabled) {
    ROS_INFO("yamabico_base: %s", res.message.c_str());
  } else {
    ROS_WARN("yamabico_base: %s", res.message.c_str());
  }
  return true;
}

void BaseRos::onBaseError(const base::Error& e) {
  ROS_WARN_THROTTLE(1.0, "yamabico_base: the base refused a %s frame (seq %u): %s", base::msgTypeName(e.type), e.seq,
                    base::errorCodeName(e.code));
}

void BaseRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = base::HostLink::Clock::now();
  const base::LinkStats& ls = link_->stats();
  const base::DecoderStats& ds = link_->decoderStats();
  const base::LinkState state = link_->state();
  const ros::WallTime wall = ros::WallTime::now();
  const double dt = (wall - last_diag_).toSec();
  const double odom_rate = dt > 0 ? (odom_count_ - odom_count_diag_) / dt : 0.0;
  odom_count_diag_ = odom_count_;
  last_diag_ = wall;

  const uint16_t flags = link_->hasStatus() ? link_->lastStatus().flags : 0;
  if (state != base::LinkState::kConnected) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                 std::string("link ") + base::linkStateName(state) + ": " + link_->lastError());
  } else if (!link_->motorsEnabled()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "connected; motors disabled (~enable_motors switches them on)");
  } else if (flags & (base::Status::kEstop | base::Status::kMotorFault | base::Status::kSonarFault |
                      base::Status::kBatteryLow)) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "connected; base reports " + flagNames(flags));
  } else if (odom_rate < cfg_.odom_rate_min && dt > 0.5) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "connected; odometry rate low");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, link_->watchdogActive() ? "connected, stopped (no command)"
                                                                                 : "connected, driving");
  }
  stat.add("link state", base::linkStateName(state));
  stat.add("motors", link_->motorsEnabled() ? "enabled" : "disabled");
  stat.add("motors held by stop commands only", link_->baseLacksMotors());
  stat.add("last error", link_->lastError());
  stat.add("port", cfg_.link.port);
  stat.add("baud", cfg_.link.baud);
  stat.add("frames in", ds.frames);
  stat.add("bytes in", ds.bytes);
  stat.add("frames out", ls.frames_out);
  stat.add("commands out", ls.commands_out);
  stat.add("garbage bytes", ds.garbage_bytes);
  stat.add("bad crc", ds.bad_crc);
  stat.add("truncated", ds.truncated);
  stat.add("oversized", ds.oversized);
  stat.add("unknown type", ls.unknown_type);
  stat.add("bad payload", ls.bad_payload);
  stat.add("missed frames", ls.missed);
  stat.add("unexpected frames", ls.unexpected);
  stat.add("base errors", ls.base_errors);
  stat.add("link losses", ls.link_losses);
  stat.add("opens", ls.opens);
  stat.add("open failures", ls.open_failures);
  stat.add("watchdog stops", ls.watchdog_stops);
  stat.add("clamped commands", ls.clamped);
  stat.add("sonar count mismatches", ls.sonar_mismatch);
  stat.add("dropped commands", dropped_commands_);
  stat.add("command age [s]", link_->commandAge(now));
  stat.add("watchdog active", link_->watchdogActive());
  stat.add("command left [mm/s]", link_->command().left_mm_s);
  stat.add("command right [mm/s]", link_->command().right_mm_s);
  stat.add("rtt [ms]", ls.rtt < 0 ? -1.0 : 1000.0 * ls.rtt);
  stat.add("odometry rate [Hz]", odom_rate);
  stat.add("odometry messages", odom_count_);
  stat.add("sonar messages", sonar_count_);
  stat.add("sonar faults", sonar_faults_);
  if (state == base::LinkState::kConnected) {
    const base::Version& v = link_->version();
    stat.addf("base firmware", "%d.%d.%d (protocol %d.%d)", v.fw_major, v.fw_minor, v.fw_patch, v.major, v.minor);
    stat.add("base watchdog [ms]", v.watchdog_ms);
  }
  if (link_->hasStatus()) {
    const base::Status& s = link_->lastStatus();
    stat.add("base flags", flagNames(s.flags));
    stat.add("battery [V]", s.battery_mv / 1000.0);
    stat.add("base rx frames", s.rx_frames);
    stat.add("base rx bad crc", s.rx_bad_crc);
    stat.add("base rx truncated", s.rx_truncated);
    stat.add("base rx garbage bytes", s.rx_garbage_bytes);
    stat.add("base last error", base::errorCodeName(s.last_error));
  }
}

}  // namespace yamabico_rl
