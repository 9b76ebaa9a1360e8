// yamabico_explorer: drives the robot with random wheel commands (sim::RandomExplorer) and can record
// the 7 front sonar ranges to a CSV file, the exploration data the Kohonen map is trained on.
// Real-time mode: one command per control period on a timer. Lockstep mode (~lockstep): one command
// per sonar message, so the simulator advances exactly as fast as this node answers.
// The recording is written one whole row at a time and flushed, so a node killed mid-run leaves a
// file of complete rows. A failed write (disk full, a file size limit) stops the node with status 1
// and a message naming the file and the rows in it; the file is cut back to the last complete row
// (a write can be partial). Health on /diagnostics.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/WheelCommand.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/node_main.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sim/explorer.h"

namespace {

struct ExplorerNodeConfig {
  yamabico_rl::sim::ExplorerConfig explorer;
  bool lockstep = false;
  double control_period = 0.2;
  int seed = 1;
  std::string record_csv;
  int front_sonars = 7;

  template <class V>
  void visit(V& v) {
    explorer.visit(v);
    v("lockstep", lockstep, 0, 1, "one command per sonar message");
    v("control_period", control_period, 0.001, 10.0, "[s] period of the commands (real-time)");
    v("seed", seed, 0, 2147483647, "random seed");
    v("record_csv", record_csv, 0, 0, "write the front sonar ranges of every message here");
    v("front_sonars", front_sonars, 1, 64, "how many sonars (0..n-1) to record");
  }
};

class Explorer {
 public:
  Explorer(ros::NodeHandle& nh, ros::NodeHandle& nh_priv) : explorer_(cfg_.explorer, 1), updater_(nh, nh_priv) {
    yamabico_rl::ros_params::load(nh_priv, cfg_);
    explorer_ = yamabico_rl::sim::RandomExplorer(cfg_.explorer, static_cast<uint64_t>(cfg_.seed));
    if (!cfg_.record_csv.empty()) {
      csv_.open(cfg_.record_csv);
      if (!csv_) throw std::runtime_error("cannot write '" + cfg_.record_csv + "': " + std::strerror(errno));
      std::string header;
      for (int i = 0; i < cfg_.front_sonars; ++i) header += (i ? ",d" : "d") + std::to_string(i);
      if (!writeRow(header + "\n")) throw std::runtime_error("cannot write '" + cfg_.record_csv + "': " + std::strerror(errno));
      ROS_INFO("yamabico_explorer: recording the %d front sonar ranges to %s", cfg_.front_sonars, cfg_.record_csv.c_str());
    }
    updater_.setHardwareID("yamabico_explorer");
    updater_.add("explorer", this, &Explorer::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(std::max(0.05, updater_.getPeriod())),
                                     [this](const ros::WallTimerEvent&) { updater_.force_update(); });
    cmd_pub_ = nh.advertise<yamabico_rl::WheelCommand>(yamabico_rl::names::kWheelCmd, 10);
    sonar_sub_ = nh.subscribe(yamabico_rl::names::kSonar, 10, &Explorer::onSonar, this, ros::TransportHints().tcpNoDelay());
    episode_sub_ = nh.subscribe(yamabico_rl::names::kEpisode, 10, &Explorer::onEpisode, this);
    if (!cfg_.lockstep) timer_ = nh.createTimer(ros::Duration(cfg_.control_period), &Explorer::onTimer, this);
  }

  /** 1 after a failed write of the recording (the node has shut ROS down), else 0. */
  int exitStatus() const { return failed_ ? 1 : 0; }

 private:
  // One whole row per write, flushed: the file holds complete rows whenever the node dies.
  bool writeRow(const std::string& row) {
    csv_.write(row.data(), static_cast<std::streamsize>(row.size()));
    csv_.flush();
    if (!csv_) return false;
    committed_bytes_ += row.size();
    return true;
  }
  void record(const yamabico_rl::SonarArray& msg) {
    if (static_cast<int>(msg.ranges.size()) < cfg_.front_sonars) {
      ++short_arrays_;
      ROS_WARN_THROTTLE(5.0, "yamabico_explorer: a sonar array of %zu ranges, fewer than front_sonars %d: not recorded",
                        msg.ranges.size(), cfg_.front_sonars);
      return;
    }
    std::string row;
    char buf[32];
    for (int i = 0; i < cfg_.front_sonars; ++i) {
      if (i) row += ',';
      const auto res = std::to_chars(buf, buf + sizeof(buf), msg.ranges[static_cast<std::size_t>(i)]);
      row.append(buf, res.ptr);
    }
    row += '\n';
    if (writeRow(row)) {
      ++rows_;
      return;
    }
    const int err = errno;
    csv_.close();
    const bool cut = ::truncate(cfg_.record_csv.c_str(), static_cast<off_t>(committed_bytes_)) == 0;
    ROS_FATAL("yamabico_explorer: writing '%s' failed (%s) after %llu rows; %s", cfg_.record_csv.c_str(),
              std::strerror(err), static_cast<unsigned long long>(rows_),
              cut ? "the file holds those rows" : "the file may end in an incomplete row");
    failed_ = true;
    ros::requestShutdown();
  }
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    using diagnostic_msgs::DiagnosticStatus;
    if (failed_)
      stat.summary(DiagnosticStatus::ERROR, "writing the recording failed");
    else if (short_arrays_)
      stat.summary(DiagnosticStatus::WARN, "sonar arrays shorter than front_sonars are not recorded");
    else
      stat.summary(DiagnosticStatus::OK, cfg_.record_csv.empty() ? "exploring" : "exploring and recording");
    stat.add("mode", cfg_.lockstep ? "lockstep" : "real time");
    stat.add("commands sent", commands_);
    stat.add("sonar messages", sonar_messages_);
    stat.add("episodes restarted", episodes_);
    stat.add("recording", cfg_.record_csv.empty() ? std::string("off") : cfg_.record_csv);
    stat.add("rows recorded", rows_);
    stat.add("short arrays not recorded", short_arrays_);
  }
  void send(const ros::Time& stamp) {
    const yamabico_rl::sim::WheelLevels l = explorer_.next();
    yamabico_rl::WheelCommand cmd;
    cmd.header.stamp = stamp;
    cmd.left = static_cast<int8_t>(l.left);
    cmd.right = static_cast<int8_t>(l.right);
    cmd_pub_.publish(cmd);
    ++commands_;
  }
  void onTimer(const ros::TimerEvent&) { send(ros::Time::now()); }
  void onSonar(const yamabico_rl::SonarArray::ConstPtr& msg) {
    if (failed_) return;
    ++sonar_messages_;
    if (csv_.is_open()) record(*msg);
    if (cfg_.lockstep && !failed_) send(msg->header.stamp);
  }
  void onEpisode(const yamabico_rl::EpisodeEvent::ConstPtr&) {
    ++episodes_;
    explorer_.restart();
  }

  ExplorerNodeConfig cfg_;
  yamabico_rl::sim::RandomExplorer explorer_;
  std::ofstream csv_;
  bool failed_ = false;
  std::uint64_t committed_bytes_ = 0;  // the file's length up to its last complete row
  std::uint64_t rows_ = 0, short_arrays_ = 0, commands_ = 0, sonar_messages_ = 0, episodes_ = 0;
  diagnostic_updater::Updater updater_;
  ros::Publisher cmd_pub_;
  ros::Subscriber sonar_sub_, episode_sub_;
  ros::Timer timer_;
  ros::WallTimer diag_timer_;
};

}  // namespace

int main(int argc, char** argv) { return yamabico_rl::runNode<Explorer>(argc, argv, "yamabico_explorer"); }
