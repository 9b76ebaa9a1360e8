#include "yamabico_rl/ros/base_emulator_ros.h"

#include <cv_bridge/cv_bridge.h>
#include <poll.h>
#include <geometry_msgs/TransformStamped.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/Scenario.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/common/params.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/ros/yaw.h"

namespace yamabico_rl {
namespace {

/** The node's, the emulated base's and the simulator's parameters, read and checked together. */
struct AllParams {
  BaseEmulatorRosConfig& node;
  base::EmulatorConfig& base;
  sim::SimConfig& sim;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    base.visit(v);
    sim.visit(v);
  }
};

}  // namespace

BaseEmulatorRos::BaseEmulatorRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), diagnostics_(nh, nh_priv, "yamabico_base_emulator") {
  AllParams all{cfg_, emu_cfg_, sim_cfg_};
  ros_params::load(nh_priv_, all);
  emu_cfg_.check();
  sim_cfg_.check();

  truth_pub_ = nh_.advertise<nav_msgs::Odometry>(names::kGroundTruth, 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(names::kWorldMarkers, 1, true);
  episode_pub_ = nh_.advertise<EpisodeEvent>(names::kEpisode, 100);
  scenario_pub_ = nh_.advertise<Scenario>(names::kScenario, 1, true);
  motors_pub_ = nh_priv_.advertise<WheelCommand>("motors", 10, true);
  if (cfg_.publish_camera) {
    image_transport::ImageTransport it(nh_);
    camera_pub_ = it.advertiseCamera(names::kCameraImage, 2);
  }

  base::BaseEmulator::Callbacks cb;
  cb.on_episode_end = [this](uint32_t episode, sim::Outcome outcome, int steps, double duration, const sim::Scenario& s) {
    EpisodeEvent ev;
    ev.header.stamp = ros::Time::now();
    ev.header.frame_id = names::kMapFrame;
    ev.episode = episode;
    ev.outcome = static_cast<uint8_t>(outcome);
    ev.outcome_name = sim::outcomeName(outcome);
    ev.steps = static_cast<uint32_t>(steps);
    ev.duration = duration;
    ev.scenario = toMsg(s);
    episode_pub_.publish(ev);
    ROS_INFO("yamabico_base_emulator: episode %u: %s after %d steps (%.1f s)", episode, ev.outcome_name.c_str(), steps,
             duration);
  };
  cb.on_episode_start = [this](uint32_t, const sim::Scenario& s) {
    scenario_pub_.publish(toMsg(s));
    markers_pub_.publish(worldMarkers(sim_cfg_, s, ros::Time::now()));
  };
  cb.on_motors = [this](const sim::WheelLevels& l, base::BaseEmulator::Clock::time_point) {
    WheelCommand m;
    m.header.stamp = ros::Time::now();
    m.left = static_cast<int8_t>(l.left);
    m.right = static_cast<int8_t>(l.right);
    motors_pub_.publish(m);
  };
  emu_ = std::make_unique<base::BaseEmulator>(emu_cfg_, sim_cfg_, cb);
  {
    WheelCommand m;  // the motors at rest, latched for late subscribers
    m.header.stamp = ros::Time::now();
    motors_pub_.publish(m);
  }
  if (cfg_.start_connected) {
    emu_->open();
    ROS_INFO("yamabico_base_emulator: base on %s, linked at %s", emu_->slavePath().c_str(), emu_->link().c_str());
    std::printf("yamabico_base_emulator: pty %s linked at %s\n", emu_->slavePath().c_str(), emu_->link().c_str());
    std::fflush(stdout);
  }

  if (cfg_.publish_map_odom) odom_sub_ = nh_.subscribe(names::kOdom, 10, &BaseEmulatorRos::onDriverOdom, this);
  connected_srv_ = nh_priv_.advertiseService("set_connected", &BaseEmulatorRos::onSetConnected, this);
  silent_srv_ = nh_priv_.advertiseService("set_silent", &BaseEmulatorRos::onSetSilent, this);
  faults_srv_ = nh_priv_.advertiseService("set_faults", &BaseEmulatorRos::onSetFaults, this);
  reset_srv_ = nh_priv_.advertiseService(names::kResetRandom, &BaseEmulatorRos::onResetRandom, this);
  set_srv_ = nh_priv_.advertiseService(names::kSetScenario, &BaseEmulatorRos::onSetScenario, this);

  diagnostics_.updater().setHardwareID("yamabico_base_emulator " + emu_cfg_.link);
  diagnostics_.updater().add("emulated base", this, &BaseEmulatorRos::diagnose);
  if (cfg_.publish_camera) {
    camera_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / cfg_.camera_rate), &BaseEmulatorRos::onCameraTimer, this);
  }
  truth_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / cfg_.truth_rate), &BaseEmulatorRos::onTruthTimer, this);
  io_thread_ = std::thread(&BaseEmulatorRos::ioLoop, this);
}

BaseEmulatorRos::~BaseEmulatorRos() {
  running_ = false;
  if (io_thread_.joinable()) io_thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  emu_->close();
}

void BaseEmulatorRos::ioLoop() {
  while (running_) {
    double wait;
    int fd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      wait = emu_->process(base::BaseEmulator::Clock::now());
      fd = emu_->fd();
    }
    // Waiting outside the lock: set_connected may close the pty meanwhile, which only ends the wait early.
    const int ms = static_cast<int>(std::ceil(std::min(wait, 0.02) * 1000.0));
    if (fd >= 0) {
      pollfd p{fd, POLLIN, 0};
      ::poll(&p, 1, ms);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    }
  }
}

void BaseEmulatorRos::onCameraTimer(const ros::WallTimerEvent&) {
  if (camera_pub_.getNumSubscribers() == 0) return;
  std_msgs::Header h;
  sensor_msgs::CameraInfo info;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    emu_->world().render(image_);
    h.stamp = ros::Time::now();
    h.frame_id = names::kCameraOpticalFrame;
    info = cameraInfo(emu_->world().camera().intrinsics(), h);
  }
  sensor_msgs::ImagePtr img = cv_bridge::CvImage(h, "bgr8", image_).toImageMsg();
  camera_pub_.publish(*img, info);
}

void BaseEmulatorRos::onTruthTimer(const ros::WallTimerEvent&) {
  nav_msgs::Odometry truth;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const sim::Pose2D p = emu_->world().robotPose();
    double v, w;
    emu_->world().robotVelocity(v, w);
    truth.pose.pose.position.x = p.x;
    truth.pose.pose.position.y = p.y;
    truth.pose.pose.orientation = yawQuaternion(p.theta);
    truth.twist.twist.linear.x = v;
    truth.twist.twist.angular.z = w;
  }
  truth.header.stamp = ros::Time::now();
  truth.header.frame_id = names::kMapFrame;
  truth.child_frame_id = names::kBaseFrame;
  truth_pub_.publish(truth);
}

void BaseEmulatorRos::onDriverOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  // map -> odom = (map -> base_link from the truth) * (odom -> base_link from the driver)^-1
  sim::Pose2D truth;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    truth = emu_->world().robotPose();
  }
  const double ox = msg->pose.pose.position.x, oy = msg->pose.pose.position.y;
  const double oth = yawOf(msg->pose.pose.orientation);
  const double th = sim::wrapAngle(truth.theta - oth);
  geometry_msgs::TransformStamped t;
  t.header.stamp = msg->header.stamp;
  t.header.frame_id = names::kMapFrame;
  t.child_frame_id = msg->header.frame_id.empty() ? names::kOdomFrame : msg->header.frame_id;
  t.transform.translation.x = truth.x - (std::cos(th) * ox - std::sin(th) * oy);
  t.transform.translation.y = truth.y - (std::sin(th) * ox + std::cos(th) * oy);
  t.transform.rotation = yawQuaternion(th);
  tf_.sendTransform(t);
}

bool BaseEmulatorRos::onSetConnected(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    if (req.data && !emu_->isOpen()) {
      emu_->open();
      ROS_INFO("yamabico_base_emulator: reconnected: base on %s, linked at %s", emu_->slavePath().c_str(),
               emu_->link().c_str());
    } else if (!req.data && emu_->isOpen()) {
      emu_->close();
      ROS_INFO("yamabico_base_emulator: disconnected (%s removed)", emu_->link().c_str());
    }
    res.success = true;
    res.message = emu_->isOpen() ? emu_->slavePath() : "disconnected";
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

bool BaseEmulatorRos::onSetSilent(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  emu_->setSilent(req.data);
  ROS_INFO("yamabico_base_emulator: %s", req.data ? "silent (a hung base)" : "speaking again");
  res.success = true;
  res.message = req.data ? "silent" : "speaking";
  return true;
}

bool BaseEmulatorRos::onSetFaults(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  emu_->setFaults(req.data);
  ROS_INFO("yamabico_base_emulator: fault injection %s", req.data ? "on" : "off");
  res.success = true;
  res.message = req.data ? "faults on" : "faults off";
  return true;
}

bool BaseEmulatorRos::onResetRandom(ResetRandom::Request& req, ResetRandom::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (req.seed >= 0) {
    emu_->startScenario(sim::ScenarioGenerator(sim_cfg_, static_cast<uint64_t>(req.seed)).next());
  } else {
    emu_->startNextScenario();  // as yamabico_sim's reset_random: the next episode's own scenario
  }
  res.scenario = toMsg(emu_->world().scenario());
  return true;
}

bool BaseEmulatorRos::onSetScenario(SetScenario::Request& req, SetScenario::Response& res) {
  sim::Scenario s;
  if (!scenarioFromRequest(req.scenario, sim_cfg_, s, res.message)) {
    res.success = false;
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  emu_->startScenario(s);
  res.success = true;
  res.message = "ok";
  return true;
}

void BaseEmulatorRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const base::EmulatorStats& s = emu_->stats();
  const base::DecoderStats& d = emu_->decoderStats();
  if (!emu_->isOpen()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "disconnected (set_connected true to reconnect)");
  } else if (emu_->silent()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "silent");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, emu_->sessionOpen() ? "session open" : "waiting for HELLO");
  }
  stat.add("pty", emu_->isOpen() ? emu_->slavePath() : std::string("none"));
  stat.add("link", emu_->link());
  stat.add("session", emu_->sessionOpen());
  stat.add("silent", emu_->silent());
  stat.add("faults enabled", emu_->faultsEnabled());
  stat.add("motors left", emu_->levels().left);
  stat.add("motors right", emu_->levels().right);
  stat.add("watchdog stopped", emu_->watchdogStopped());
  stat.add("motors enabled", emu_->motorsEnabled());
  stat.add("frames out", s.frames_out);
  stat.add("bytes out", s.bytes_out);
  stat.add("overflow bytes", s.overflow_bytes);
  stat.add("injected garbage bytes", s.injected_garbage_bytes);
  stat.add("injected garbage bursts", s.injected_garbage_bursts);
  stat.add("injected dropped", s.injected_dropped);
  stat.add("injected bad crc", s.injected_bad_crc);
  stat.add("injected truncated", s.injected_truncated);
  stat.add("hellos", s.hellos);
  stat.add("session timeouts", s.session_timeouts);
  stat.add("commands", s.commands);
  stat.add("errors sent", s.errors_sent);
  stat.add("watchdog stops", s.watchdog_stops);
  stat.add("disconnects", s.disconnects);
  stat.add("episodes", s.episodes);
  stat.add("successes", s.successes);
  stat.add("episode", emu_->episode());
  stat.add("physics steps", s.physics_steps);
  stat.add("skipped physics steps", s.skipped_steps);
  stat.add("rx frames", d.frames);
  stat.add("rx garbage bytes", d.garbage_bytes);
  stat.add("rx bad crc", d.bad_crc);
  stat.add("rx truncated", d.truncated);
  stat.add("rx oversized", d.oversized);
}

}  // namespace yamabico_rl
