#pragma once
// Shared by the base rostests (driver against the emulator): /diagnostics by task, the emulated
// motors, services, waiting with timeouts (test_common.h).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>

#include <map>
#include <string>

#include "test_common.h"
#include "yamabico_rl/WheelCommand.h"

namespace yamabico_rl {
namespace test {

/** @brief The newest status of one diagnostics task (matched by a substring of its name). */
struct DiagTask {
  bool seen = false;
  int level = -1;
  std::string message;
  std::map<std::string, std::string> values;
  ros::Time received;
  std::string get(const std::string& k) const {
    auto it = values.find(k);
    return it == values.end() ? std::string() : it->second;
  }
  double num(const std::string& k) const {
    const std::string v = get(k);
    return v.empty() ? -1.0 : std::stod(v);
  }
};

/** @brief Everything a base test watches: driver and emulator diagnostics, the emulated motors. */
class BaseWatcher {
 public:
  BaseWatcher() {
    diag_sub_ = nh_.subscribe("/diagnostics", 100, &BaseWatcher::onDiag, this);
    motors_sub_ = nh_.subscribe("/yamabico_base_emulator/motors", 100, &BaseWatcher::onMotors, this);
  }
  void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
    for (const auto& s : msg->status) {
      DiagTask* t = nullptr;
      if (s.name.find("serial link") != std::string::npos) t = &driver;
      if (s.name.find("emulated base") != std::string::npos) t = &emulator;
      if (!t) continue;
      t->seen = true;
      t->level = s.level;
      t->message = s.message;
      t->values.clear();
      for (const auto& kv : s.values) t->values[kv.key] = kv.value;
      t->received = ros::Time::now();
    }
  }
  void onMotors(const WheelCommand::ConstPtr& msg) {
    motors = *msg;
    motors_seen = true;
    ++motors_count;
  }
  bool connected() const { return driver.seen && driver.get("link state") == "connected"; }
  bool motorsAre(int left, int right) const { return motors_seen && motors.left == left && motors.right == right; }
  /** @brief Waits for the next diagnostics of both tasks (so that the values are fresh). */
  bool freshDiagnostics(double timeout = 3.0) {
    const ros::Time t = ros::Time::now();
    return waitFor([&] { return driver.received > t && emulator.received > t; }, timeout);
  }
  bool call(const std::string& service, bool value) {
    std_srvs::SetBool s;
    s.request.data = value;
    if (!ros::service::waitForService(service, ros::Duration(5.0))) return false;
    return ros::service::call(service, s) && s.response.success;
  }

  DiagTask driver, emulator;
  WheelCommand motors;
  bool motors_seen = false;
  int motors_count = 0;

 private:
  ros::NodeHandle nh_;
  ros::Subscriber diag_sub_, motors_sub_;
};

/** @brief Publishes one wheel command at a fixed rate while enabled (a stand-in for the policy). */
class CommandSource {
 public:
  explicit CommandSource(double rate = 10.0) {
    pub_ = nh_.advertise<WheelCommand>("wheel_cmd", 10);
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate), [this](const ros::WallTimerEvent&) {
      if (!enabled) return;
      WheelCommand c;
      c.header.stamp = ros::Time::now();
      c.left = static_cast<int8_t>(left);
      c.right = static_cast<int8_t>(right);
      pub_.publish(c);
      last_sent = ros::WallTime::now();
    });
  }
  bool connected() const { return pub_.getNumSubscribers() > 0; }
  bool enabled = false;
  int left = 0, right = 0;
  ros::WallTime last_sent;

 private:
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
};

}  // namespace test
}  // namespace yamabico_rl
