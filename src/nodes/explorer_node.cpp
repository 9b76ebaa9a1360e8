// yamabico_explorer: drives the robot with random wheel commands (sim::RandomExplorer) and can record
// the 7 front sonar ranges to a CSV file, the exploration data the Kohonen map is trained on.
// Real-time mode: one command per control period on a timer. Lockstep mode (~lockstep): one command
// per sonar message, so the simulator advances exactly as fast as this node answers.
// The recording is written one whole row at a time and flushed, so a node killed mid-run leaves a
// file of complete rows. A failed write (disk full, an I/O error) stops the node with status 1 and
// a message naming the file and the rows in it; the file is cut back to the last complete row (a
// write can be partial). An existing recording of the same sonars is continued, never emptied: a
// node respawned by roslaunch goes on where it stopped. Health on /diagnostics.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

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
    if (!cfg_.record_csv.empty()) openRecording();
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
  static std::string errorText(int err) { return err ? std::strerror(err) : "unknown error"; }

  // A new file gets the header. An existing one (a respawned node, or a recording resumed) must be
  // a recording of the same sonars; it is continued after its last complete row, never emptied.
  void openRecording() {
    const std::string& path = cfg_.record_csv;
    std::string header;
    for (int i = 0; i < cfg_.front_sonars; ++i) header += (i ? ",d" : "d") + std::to_string(i);
    std::string text;  // the existing file's bytes (a recording: some MB at most)
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {  // (not a device such as /dev/full)
      std::ifstream in(path, std::ios::binary);
      std::ostringstream os;
      if (st.st_size > 0) os << in.rdbuf();
      text = os.str();
      if (text.size() != static_cast<std::size_t>(st.st_size))
        throw std::runtime_error("record_csv '" + path + "' exists but cannot be read (" + std::to_string(text.size()) +
                                 " of " + std::to_string(st.st_size) + " bytes): it is not emptied; name another file");
    }
    const std::uint64_t size = text.size();
    const std::size_t last_nl = text.rfind('\n');
    const std::uint64_t last_newline = last_nl == std::string::npos ? 0 : last_nl + 1;  // end of the last whole row
    const auto newlines = static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
    std::string first_line = text.substr(0, std::min<std::size_t>(text.find('\n'), 4096));
    if (!first_line.empty() && first_line.back() == '\r') first_line.pop_back();
    if (size > 0) {
      if (newlines == 0 || first_line != header)
        throw std::runtime_error("record_csv '" + path + "' exists and is not a recording of " +
                                 std::to_string(cfg_.front_sonars) + " sonars (its first line is '" +
                                 first_line.substr(0, 80) + "', expected '" + header +
                                 "'): name another file or move this one away");
      if (last_newline < size) {
        if (::truncate(path.c_str(), static_cast<off_t>(last_newline)) != 0)
          throw std::runtime_error("cannot cut the incomplete last row of '" + path + "': " + errorText(errno));
        ROS_WARN("yamabico_explorer: '%s' ended in an incomplete row (%llu bytes): removed", path.c_str(),
                 static_cast<unsigned long long>(size - last_newline));
      }
      committed_bytes_ = last_newline;
      rows_before_ = newlines - 1;
      errno = 0;
      csv_.open(path, std::ios::app | std::ios::binary);
      if (!csv_) throw std::runtime_error("cannot write '" + path + "': " + errorText(errno));
      ROS_INFO("yamabico_explorer: continuing the recording %s after its %llu rows (%d front sonar ranges per row)",
               path.c_str(), static_cast<unsigned long long>(rows_before_), cfg_.front_sonars);
      return;
    }
    errno = 0;
    csv_.open(path, std::ios::trunc | std::ios::binary);
    if (!csv_) throw std::runtime_error("cannot write '" + path + "': " + errorText(errno));
    int err = 0;
    if (!writeRow(header + "\n", &err)) {
      csv_.close();
      if (::truncate(path.c_str(), 0) != 0) { /* a device such as /dev/full: nothing to cut */ }
      throw std::runtime_error("cannot write '" + path + "': " + errorText(err));
    }
    ROS_INFO("yamabico_explorer: recording the %d front sonar ranges to %s", cfg_.front_sonars, path.c_str());
  }

  // One whole row per write, flushed: the file holds complete rows whenever the node dies. On a
  // failure *err is the write's errno (0 when the stream gave none).
  bool writeRow(const std::string& row, int* err) {
    errno = 0;
    csv_.write(row.data(), static_cast<std::streamsize>(row.size()));
    csv_.flush();
    *err = errno;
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
    int err = 0;
    if (writeRow(row, &err)) {
      ++rows_;
      return;
    }
    csv_.close();  // (it may write the buffered part of the row again: the truncate below removes it)
    const bool cut = ::truncate(cfg_.record_csv.c_str(), static_cast<off_t>(committed_bytes_)) == 0;
    ROS_FATAL("yamabico_explorer: writing '%s' failed (%s) after %llu rows; %s", cfg_.record_csv.c_str(),
              errorText(err).c_str(), static_cast<unsigned long long>(rows_before_ + rows_),
              cut ? "the file holds those rows" : "the file may end in an incomplete row");
    failed_ = true;
    updater_.force_update();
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
    stat.add("rows in the file before", rows_before_);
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
  void onTimer(const ros::TimerEvent&) {
    if (!failed_) send(ros::Time::now());
  }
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
  std::uint64_t rows_before_ = 0;      // rows the file held when the node started (a continued recording)
  std::uint64_t rows_ = 0, short_arrays_ = 0, commands_ = 0, sonar_messages_ = 0, episodes_ = 0;
  diagnostic_updater::Updater updater_;
  ros::Publisher cmd_pub_;
  ros::Subscriber sonar_sub_, episode_sub_;
  ros::Timer timer_;
  ros::WallTimer diag_timer_;
};

}  // namespace

int main(int argc, char** argv) { return yamabico_rl::runNode<Explorer>(argc, argv, "yamabico_explorer"); }
