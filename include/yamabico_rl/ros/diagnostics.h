#pragma once
/**
 * @file diagnostics.h
 * @brief The one diagnostics setup of every node: a diagnostic_updater::Updater with the node's hardware id,
 * published on /diagnostics every `diagnostic_period` seconds of wall time (diagnostic_updater's own private
 * parameter, default 1 s), whatever the ROS clock does (in lockstep simulated time runs many times faster, or
 * stands still while nobody answers). Each node adds its tasks to updater(); force() publishes at once (a
 * fault that must be seen before the node stops).
 */
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <algorithm>
#include <functional>
#include <string>

namespace yamabico_rl {

class NodeDiagnostics {
 public:
  /** @param before, when given, runs on each period before the status is published (e.g. a clock check) */
  NodeDiagnostics(ros::NodeHandle& nh, ros::NodeHandle& nh_priv, const std::string& hardware_id,
                  std::function<void()> before = {})
      : updater_(nh, nh_priv), before_(std::move(before)) {
    updater_.setHardwareID(hardware_id);
    timer_ = nh.createWallTimer(ros::WallDuration(std::max(0.05, updater_.getPeriod())), [this](const ros::WallTimerEvent&) {
      if (before_) before_();
      updater_.force_update();
    });
  }
  diagnostic_updater::Updater& updater() { return updater_; }
  /** @brief Publishes the status now. */
  void force() { updater_.force_update(); }

 private:
  diagnostic_updater::Updater updater_;
  std::function<void()> before_;
  ros::WallTimer timer_;
};

}  // namespace yamabico_rl
