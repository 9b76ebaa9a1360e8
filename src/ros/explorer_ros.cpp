#include "yamabico_rl/ros/explorer_ros.h"

#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sim/sim_config.h"

namespace yamabico_rl {

ExplorerRos::ExplorerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : explorer_(cfg_.explorer, 1), diagnostics_(nh, nh_priv, "yamabico_explorer") {
  ros_params::load(nh_priv, cfg_);
  explorer_ = sim::RandomExplorer(cfg_.explorer, static_cast<uint64_t>(cfg_.seed));
  double control_period = 0.0;
  if (!cfg_.lockstep) {
    if (cfg_.sim_config.empty()) {
      throw ParamError("parameter '" + nh_priv.resolveName("sim_config") +
                       "' is empty: in real time the commands come every control_period of the simulator's sim.yaml");
    }
    sim::SimConfig sim;
    loadYamlParams(cfg_.sim_config, sim);
    control_period = sim.control_period;
  }
  if (!cfg_.record_csv.empty()) {
    recording_ = std::make_unique<sonar::ExplorationRecorder>(cfg_.record_csv, cfg_.front_sonars,
                                                              sonar::ExplorationRecorder::Open::kContinue);
    if (recording_->trimmedBytes() > 0) {
      ROS_WARN("yamabico_explorer: '%s' ended in an incomplete row (%llu bytes): removed", cfg_.record_csv.c_str(),
               static_cast<unsigned long long>(recording_->trimmedBytes()));
    }
    if (recording_->rowsBefore() > 0) {
      ROS_INFO("yamabico_explorer: continuing the recording %s after its %llu rows (%d front sonar ranges per row)",
               cfg_.record_csv.c_str(), static_cast<unsigned long long>(recording_->rowsBefore()), cfg_.front_sonars);
    } else {
      ROS_INFO("yamabico_explorer: recording the %d front sonar ranges to %s", cfg_.front_sonars, cfg_.record_csv.c_str());
    }
  }
  diagnostics_.updater().add("explorer", this, &ExplorerRos::diagnose);
  cmd_pub_ = nh.advertise<WheelCommand>(names::kWheelCmd, 10);
  sonar_sub_ = nh.subscribe(names::kSonar, 10, &ExplorerRos::onSonar, this, ros::TransportHints().tcpNoDelay());
  episode_sub_ = nh.subscribe(names::kEpisode, 10, &ExplorerRos::onEpisode, this);
  if (!cfg_.lockstep) {
    timer_ = nh.createTimer(ros::Duration(control_period), [this](const ros::TimerEvent&) {
      if (!failed_) send(ros::Time::now());
    });
  }
}

void ExplorerRos::record(const SonarArray& msg) {
  if (static_cast<int>(msg.ranges.size()) < cfg_.front_sonars) {
    ++short_arrays_;
    ROS_WARN_THROTTLE(5.0, "yamabico_explorer: a sonar array of %zu ranges, fewer than front_sonars %d: not recorded",
                      msg.ranges.size(), cfg_.front_sonars);
    return;
  }
  try {
    recording_->append(msg.ranges.data());
  } catch (const sonar::DataError& e) {
    ROS_FATAL("yamabico_explorer: %s", e.what());
    failed_ = true;
    diagnostics_.force();
    ros::requestShutdown();
  }
}

void ExplorerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  using diagnostic_msgs::DiagnosticStatus;
  if (failed_)
    stat.summary(DiagnosticStatus::ERROR, "writing the recording failed");
  else if (short_arrays_)
    stat.summary(DiagnosticStatus::WARN, "sonar arrays shorter than front_sonars are not recorded");
  else
    stat.summary(DiagnosticStatus::OK, recording_ ? "exploring and recording" : "exploring");
  stat.add("mode", cfg_.lockstep ? "lockstep" : "real time");
  stat.add("commands sent", commands_);
  stat.add("sonar messages", sonar_messages_);
  stat.add("episodes restarted", episodes_);
  stat.add("recording", recording_ ? cfg_.record_csv : std::string("off"));
  stat.add("rows recorded", recording_ ? recording_->rows() : 0);
  stat.add("rows in the file before", recording_ ? recording_->rowsBefore() : 0);
  stat.add("short arrays not recorded", short_arrays_);
}

void ExplorerRos::send(const ros::Time& stamp) {
  const sim::WheelLevels l = explorer_.next();
  WheelCommand cmd;
  cmd.header.stamp = stamp;
  cmd.left = static_cast<int8_t>(l.left);
  cmd.right = static_cast<int8_t>(l.right);
  cmd_pub_.publish(cmd);
  ++commands_;
}

void ExplorerRos::onSonar(const SonarArray::ConstPtr& msg) {
  if (failed_) return;
  ++sonar_messages_;
  if (recording_) record(*msg);
  if (cfg_.lockstep && !failed_) send(msg->header.stamp);
}

void ExplorerRos::onEpisode(const EpisodeEvent::ConstPtr&) {
  ++episodes_;
  explorer_.restart();
}

}  // namespace yamabico_rl
