#include "yamabico_rl/ros/sim_ros.h"

#include <boost/make_shared.hpp>
#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <pluginlib/class_list_macros.hpp>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Range.h>
#include <visualization_msgs/MarkerArray.h>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/common/seeds.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/wrapper_nodelet.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/ros/yaw.h"

namespace yamabico_rl {
namespace {

// Lockstep clock starts here rather than at 0, which ROS treats as "no time".
const ros::Time kLockstepEpoch(1.0);

/** The node's own parameters and the simulator's, read and checked together. */
struct NodeAndSimParams {
  SimRosConfig& node;
  sim::SimConfig& sim;
  template <class V>
  void visit(V& v) {
    node.visit(v);
    sim.visit(v);
  }
};

/** Pose of `p` expressed in the frame whose origin is `origin`. */
sim::Pose2D relativePose(const sim::Pose2D& origin, const sim::Pose2D& p) {
  const double c = std::cos(origin.theta), s = std::sin(origin.theta);
  const double dx = p.x - origin.x, dy = p.y - origin.y;
  return sim::Pose2D{c * dx + s * dy, -s * dx + c * dy, sim::wrapAngle(p.theta - origin.theta)};
}

}  // namespace

SimRos::SimRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), diagnostics_(nh, nh_priv, "yamabico_sim") {
  NodeAndSimParams all{cfg_, sim_cfg_};
  ros_params::load(nh_priv_, all);
  sim_cfg_.check();
  world_ = std::make_unique<sim::World>(sim_cfg_);
  if (!cfg_.scenario_file.empty()) {
    scenarios_ = sim::loadScenarios(cfg_.scenario_file, sim_cfg_);
    ROS_INFO("yamabico_sim: %zu scenarios from %s", scenarios_.size(), cfg_.scenario_file.c_str());
  }

  sonar_pub_ = nh_.advertise<SonarArray>(names::kSonar, 10);
  for (int i = 0; i < sim_cfg_.sonar.count; ++i) {
    range_pubs_.push_back(nh_.advertise<sensor_msgs::Range>(names::kSonarRangePrefix + std::to_string(i), 10));
  }
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>(names::kOdom, 10);
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>(names::kGroundTruth, 10);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(names::kWorldMarkers, 1, true);
  episode_pub_ = nh_.advertise<EpisodeEvent>(names::kEpisode, 100);
  scenario_pub_ = nh_.advertise<Scenario>(names::kScenario, 1, true);
  if (cfg_.publish_camera) {
    image_transport::ImageTransport it(nh_);
    camera_pub_ = it.advertiseCamera(names::kCameraImage, 2);
  }
  if (cfg_.lockstep) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10, true);
  diagnostics_.updater().add("simulator", this, &SimRos::diagnose);

  startEpisode(nextScenario());
  if (cfg_.lockstep) {
    publishClock();
    publishSensors(stamp());
    publishCamera(stamp());
    kick_timer_ = nh_.createWallTimer(ros::WallDuration(cfg_.lockstep_kick), &SimRos::onKickTimer, this);
  } else {
    physics_timer_ = nh_.createWallTimer(ros::WallDuration(sim_cfg_.physics_dt), &SimRos::onPhysicsTimer, this);
    sensor_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / cfg_.sensor_rate), &SimRos::onSensorTimer, this);
    if (cfg_.publish_camera && !sameRate()) {
      camera_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / cfg_.camera_rate), &SimRos::onCameraTimer, this);
    }
  }
  ROS_INFO("yamabico_sim: %s mode, control period %.3f s (%d physics steps of %.3f s), seed %ld",
           cfg_.lockstep ? "lockstep" : "real-time", sim_cfg_.control_period, sim_cfg_.physicsStepsPerControl(),
           sim_cfg_.physics_dt, static_cast<long>(sim_cfg_.seed));
  // Last: in a nodelet manager the callbacks may start at once, on another thread.
  cmd_sub_ = nh_.subscribe(names::kWheelCmd, 10, &SimRos::onWheelCommand, this, ros::TransportHints().tcpNoDelay());
  reset_srv_ = nh_priv_.advertiseService(names::kResetRandom, &SimRos::onResetRandom, this);
  set_srv_ = nh_priv_.advertiseService(names::kSetScenario, &SimRos::onSetScenario, this);
  motors_marker_pub_ = nh_.advertise<visualization_msgs::Marker>(names::kMotorsMarker, 1, true);
  motors_marker_pub_.publish(motorsMarker(true, names::kBaseFrame, stamp()));
  enable_srv_ = nh_priv_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      names::kEnableMotors, [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) { return setMotors(true, res); });
  disable_srv_ = nh_priv_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
      names::kDisableMotors, [this](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) { return setMotors(false, res); });
}

bool SimRos::setMotors(bool enabled, std_srvs::Trigger::Response& res) {
  motors_enabled_ = enabled;
  if (!enabled) cmd_ = sim::WheelLevels();
  motors_marker_pub_.publish(motorsMarker(enabled, names::kBaseFrame, stamp()));
  res.success = true;
  res.message = enabled ? "motors enabled: the next wheel command drives"
                        : "motors disabled: every wheel command is applied as stop until ~enable_motors";
  ROS_INFO("yamabico_sim: %s", res.message.c_str());
  diagnostics_.force();
  return true;
}

ros::Time SimRos::stamp() const {
  if (cfg_.lockstep) return kLockstepEpoch + ros::Duration(world_->time());
  return ros::Time::now();
}

void SimRos::publishClock() {
  rosgraph_msgs::Clock c;
  c.clock = stamp();
  clock_pub_.publish(c);
}

sim::Scenario SimRos::nextScenario() {
  // Random scenario of episode e: drawn from its own stream, as the in-process trainer draws it.
  if (scenarios_.empty()) {
    return sim::ScenarioGenerator(sim_cfg_, streamSeed(static_cast<uint64_t>(sim_cfg_.seed), episode_, kStreamScenario)).next();
  }
  const sim::Scenario s = scenarios_[next_scenario_];
  next_scenario_ = (next_scenario_ + 1) % scenarios_.size();
  return s;
}

void SimRos::startEpisode(const sim::Scenario& s) {
  world_->reset(s);
  cmd_ = sim::WheelLevels();
  physics_in_period_ = 0;
  odom_origin_ = s.robot;
  scenario_pub_.publish(toMsg(s));
  publishWorld();
}

void SimRos::endEpisode(sim::Outcome outcome) {
  EpisodeEvent ev;
  ev.header.stamp = stamp();
  ev.header.frame_id = names::kMapFrame;
  ev.episode = episode_;
  ev.outcome = static_cast<uint8_t>(outcome);
  ev.outcome_name = sim::outcomeName(outcome);
  ev.steps = static_cast<uint32_t>(world_->steps());
  ev.duration = world_->episodeTime();
  ev.scenario = toMsg(world_->scenario());
  episode_pub_.publish(ev);
  if (outcome == sim::Outcome::Success) ++successes_;
  ++episode_;
  ROS_INFO("episode %u: %-9s after %3u steps (%5.1f s)   success rate %u/%u = %.1f %%", ev.episode,
           ev.outcome_name.c_str(), ev.steps, ev.duration, successes_, episode_, 100.0 * successes_ / episode_);
  if (cfg_.max_episodes > 0 && episode_ >= static_cast<uint32_t>(cfg_.max_episodes)) {
    ROS_INFO("yamabico_sim: %u episodes done, shutting down", episode_);
    ros::shutdown();
  }
}

void SimRos::finishPeriod(const sim::StepResult& r) {
  if (r.outcome == sim::Outcome::None) return;
  const ros::Time t = stamp();
  endEpisode(r.outcome);  // first: whoever pairs states with events then knows the sensors at t are terminal
  publishSensors(t);      // the terminal observation: sonar and (lockstep) camera
  if (cfg_.lockstep) publishCamera(t);
  if (cfg_.auto_reset) {
    startEpisode(nextScenario());
    if (cfg_.lockstep) {
      publishSensors(t);
      publishCamera(t);
    }
  }
}

void SimRos::onWheelCommand(const WheelCommand::ConstPtr& msg) {
  const sim::WheelLevels levels{msg->left, msg->right};
  if (!levels.valid()) {
    ++dropped_commands_;
    ROS_WARN_THROTTLE(1.0, "yamabico_sim: dropped wheel command (%d, %d): levels must be -1, 0 or +1", msg->left,
                      msg->right);
    return;
  }
  ++commands_;
  last_cmd_wall_ = ros::WallTime::now();
  if (!cfg_.lockstep) {
    cmd_ = motors_enabled_ ? levels : sim::WheelLevels();
    return;
  }
  if (world_->outcome() != sim::Outcome::None) {
    // Episode over and not reset automatically: wait for a reset service call.
    ROS_WARN_THROTTLE(2.0, "yamabico_sim: episode over; call ~reset_random or ~set_scenario");
    return;
  }
  const sim::StepResult r = world_->step(motors_enabled_ ? levels : sim::WheelLevels());
  publishClock();
  const ros::Time t = stamp();
  if (r.outcome == sim::Outcome::None) {
    publishSensors(t);
    publishCamera(t);
  } else {
    finishPeriod(r);
  }
}

void SimRos::onPhysicsTimer(const ros::WallTimerEvent&) {
  if (world_->outcome() != sim::Outcome::None) return;  // waiting for a reset
  if ((ros::WallTime::now() - last_cmd_wall_).toSec() > cfg_.cmd_timeout) cmd_ = sim::WheelLevels();
  world_->physicsStep(cmd_);
  if (++physics_in_period_ >= sim_cfg_.physicsStepsPerControl()) {
    physics_in_period_ = 0;
    finishPeriod(world_->endControlPeriod());
  }
}

bool SimRos::sameRate() const { return cfg_.publish_camera && std::abs(cfg_.camera_rate - cfg_.sensor_rate) < 1e-9; }

void SimRos::onSensorTimer(const ros::WallTimerEvent&) {
  const ros::Time t = stamp();
  publishSensors(t);
  if (sameRate()) publishCamera(t);  // one instant: the policy pairs sonar and camera by this stamp
}
void SimRos::onCameraTimer(const ros::WallTimerEvent&) { publishCamera(stamp()); }

void SimRos::onKickTimer(const ros::WallTimerEvent&) {
  if ((ros::WallTime::now() - last_cmd_wall_).toSec() < cfg_.lockstep_kick) return;
  publishClock();
  publishSensors(stamp());
  publishCamera(stamp());
}

void SimRos::publishSensors(const ros::Time& t) {
  world_->sonar(sonar_);
  const sim::SonarConfig& sc = sim_cfg_.sonar;
  SonarArray arr;
  arr.header.stamp = t;
  arr.header.frame_id = names::kBaseFrame;
  arr.min_range = static_cast<float>(sc.min_range);
  arr.max_range = static_cast<float>(sc.max_range);
  arr.field_of_view = static_cast<float>(sim::deg2rad(sc.fov_deg));
  for (const sim::SonarReading& r : sonar_) {
    arr.ranges.push_back(static_cast<float>(r.range));
    arr.angles.push_back(static_cast<float>(r.angle));
    if (range_pubs_[r.index].getNumSubscribers() == 0) continue;
    sensor_msgs::Range range;
    range.header.stamp = t;
    range.header.frame_id = names::kSonarFramePrefix + std::to_string(r.index);
    range.radiation_type = sensor_msgs::Range::ULTRASOUND;
    range.field_of_view = arr.field_of_view;
    range.min_range = arr.min_range;
    range.max_range = arr.max_range;
    range.range = static_cast<float>(r.range);
    range_pubs_[r.index].publish(range);
  }
  sonar_pub_.publish(arr);

  // Odometry: odom is the episode's start pose (the robot is teleported at each reset, so the
  // map -> odom transform changes then; within an episode odometry is continuous and exact).
  const sim::Pose2D pose = world_->robotPose();
  const sim::Pose2D rel = relativePose(odom_origin_, pose);
  double v, w;
  world_->robotVelocity(v, w);
  nav_msgs::Odometry odom;
  odom.header.stamp = t;
  odom.header.frame_id = names::kOdomFrame;
  odom.child_frame_id = names::kBaseFrame;
  odom.pose.pose.position.x = rel.x;
  odom.pose.pose.position.y = rel.y;
  odom.pose.pose.orientation = yawQuaternion(rel.theta);
  odom.twist.twist.linear.x = v;
  odom.twist.twist.angular.z = w;
  odom_pub_.publish(odom);
  nav_msgs::Odometry truth = odom;
  truth.header.frame_id = names::kMapFrame;
  truth.pose.pose.position.x = pose.x;
  truth.pose.pose.position.y = pose.y;
  truth.pose.pose.orientation = yawQuaternion(pose.theta);
  truth_pub_.publish(truth);

  geometry_msgs::TransformStamped map_odom, odom_base;
  map_odom.header.stamp = t;
  map_odom.header.frame_id = names::kMapFrame;
  map_odom.child_frame_id = names::kOdomFrame;
  map_odom.transform.translation.x = odom_origin_.x;
  map_odom.transform.translation.y = odom_origin_.y;
  map_odom.transform.rotation = yawQuaternion(odom_origin_.theta);
  odom_base.header = odom.header;
  odom_base.child_frame_id = names::kBaseFrame;
  odom_base.transform.translation.x = rel.x;
  odom_base.transform.translation.y = rel.y;
  odom_base.transform.rotation = odom.pose.pose.orientation;
  tf_.sendTransform({map_odom, odom_base});
}

void SimRos::publishCamera(const ros::Time& t) {
  if (!cfg_.publish_camera || camera_pub_.getNumSubscribers() == 0) return;
  const sim::CameraIntrinsics& k = world_->camera().intrinsics();
  std_msgs::Header h;
  h.stamp = t;
  h.frame_id = names::kCameraOpticalFrame;
  // Rendered straight into the message's buffer (no copy), published by shared pointer: subscribers
  // in the same nodelet manager get this very message.
  sensor_msgs::ImagePtr img = boost::make_shared<sensor_msgs::Image>();
  img->header = h;
  img->width = static_cast<uint32_t>(k.width);
  img->height = static_cast<uint32_t>(k.height);
  img->encoding = "bgr8";
  img->is_bigendian = 0;
  img->step = 3 * img->width;
  img->data.resize(static_cast<size_t>(img->step) * img->height);
  cv::Mat view(k.height, k.width, CV_8UC3, img->data.data(), img->step);
  world_->render(view);
  if (view.data != img->data.data()) {  // the renderer reallocated (another size): copy what it drew
    img = cv_bridge::CvImage(h, "bgr8", view).toImageMsg();
  }
  sensor_msgs::CameraInfoPtr info = boost::make_shared<sensor_msgs::CameraInfo>(cameraInfo(k, h));
  camera_pub_.publish(img, info);
}

void SimRos::publishWorld() { markers_pub_.publish(worldMarkers(sim_cfg_, world_->scenario(), stamp())); }

bool SimRos::onResetRandom(ResetRandom::Request& req, ResetRandom::Response& res) {
  if (world_->outcome() == sim::Outcome::None) endEpisode(sim::Outcome::Reset);
  sim::Scenario s;
  if (req.seed >= 0) s = sim::ScenarioGenerator(sim_cfg_, static_cast<uint64_t>(req.seed)).next();
  else s = nextScenario();
  startEpisode(s);
  res.scenario = toMsg(s);
  publishSensors(stamp());
  publishCamera(stamp());
  return true;
}

bool SimRos::onSetScenario(SetScenario::Request& req, SetScenario::Response& res) {
  sim::Scenario s;
  if (!scenarioFromRequest(req.scenario, sim_cfg_, s, res.message)) {
    res.success = false;
    ROS_WARN("yamabico_sim: %s", res.message.c_str());
    return true;
  }
  if (world_->outcome() == sim::Outcome::None) endEpisode(sim::Outcome::Reset);
  startEpisode(s);
  publishSensors(stamp());
  publishCamera(stamp());
  res.success = true;
  res.message = "ok";
  return true;
}

void SimRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  if (motors_enabled_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, cfg_.lockstep ? "lockstep" : "real-time");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, std::string(cfg_.lockstep ? "lockstep" : "real-time") +
                                                              "; motors disabled (~enable_motors switches them on)");
  }
  stat.add("motors", motors_enabled_ ? "enabled" : "disabled");
  stat.add("episode", episode_);
  stat.add("successes", successes_);
  stat.add("steps in episode", world_->steps());
  stat.add("wheel commands", commands_);
  stat.add("dropped wheel commands", dropped_commands_);
  stat.add("sim time [s]", world_->time());
}

// ---------------------------------------------------------------------------------------------------------
// Nodelet: the same simulator inside a nodelet manager (camera images to the tracker without a copy;
// launch/sim_nodelets.launch). max_episodes ends the whole manager, as it ends the node.

class YamabicoSimNodelet : public WrapperNodelet<SimRos> {};

}  // namespace yamabico_rl

PLUGINLIB_EXPORT_CLASS(yamabico_rl::YamabicoSimNodelet, nodelet::Nodelet)
