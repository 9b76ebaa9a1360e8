// yamabico_explorer: drives the robot with random wheel commands (sim::RandomExplorer) and can record
// the 7 front sonar ranges to a CSV file, the exploration data the Kohonen map is trained on.
// Real-time mode: one command per control period on a timer. Lockstep mode (~lockstep): one command
// per sonar message, so the simulator advances exactly as fast as this node answers.
#include <ros/ros.h>

#include <fstream>
#include <iomanip>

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
  Explorer(ros::NodeHandle& nh, ros::NodeHandle& nh_priv) : explorer_(cfg_.explorer, 1) {
    yamabico_rl::ros_params::load(nh_priv, cfg_);
    explorer_ = yamabico_rl::sim::RandomExplorer(cfg_.explorer, static_cast<uint64_t>(cfg_.seed));
    if (!cfg_.record_csv.empty()) {
      csv_.open(cfg_.record_csv);
      if (!csv_) throw std::runtime_error("cannot write '" + cfg_.record_csv + "'");
      for (int i = 0; i < cfg_.front_sonars; ++i) csv_ << (i ? "," : "") << "d" << i;
      csv_ << "\n" << std::setprecision(5);
      ROS_INFO("yamabico_explorer: recording the %d front sonar ranges to %s", cfg_.front_sonars, cfg_.record_csv.c_str());
    }
    cmd_pub_ = nh.advertise<yamabico_rl::WheelCommand>(yamabico_rl::names::kWheelCmd, 10);
    sonar_sub_ = nh.subscribe(yamabico_rl::names::kSonar, 10, &Explorer::onSonar, this, ros::TransportHints().tcpNoDelay());
    episode_sub_ = nh.subscribe(yamabico_rl::names::kEpisode, 10, &Explorer::onEpisode, this);
    if (!cfg_.lockstep) timer_ = nh.createTimer(ros::Duration(cfg_.control_period), &Explorer::onTimer, this);
  }

 private:
  void send(const ros::Time& stamp) {
    const yamabico_rl::sim::WheelLevels l = explorer_.next();
    yamabico_rl::WheelCommand cmd;
    cmd.header.stamp = stamp;
    cmd.left = static_cast<int8_t>(l.left);
    cmd.right = static_cast<int8_t>(l.right);
    cmd_pub_.publish(cmd);
  }
  void onTimer(const ros::TimerEvent&) { send(ros::Time::now()); }
  void onSonar(const yamabico_rl::SonarArray::ConstPtr& msg) {
    if (csv_.is_open() && static_cast<int>(msg->ranges.size()) >= cfg_.front_sonars) {
      for (int i = 0; i < cfg_.front_sonars; ++i) csv_ << (i ? "," : "") << msg->ranges[i];
      csv_ << "\n";
    }
    if (cfg_.lockstep) send(msg->header.stamp);
  }
  void onEpisode(const yamabico_rl::EpisodeEvent::ConstPtr&) { explorer_.restart(); }

  ExplorerNodeConfig cfg_;
  yamabico_rl::sim::RandomExplorer explorer_;
  std::ofstream csv_;
  ros::Publisher cmd_pub_;
  ros::Subscriber sonar_sub_, episode_sub_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) { return yamabico_rl::runNode<Explorer>(argc, argv, "yamabico_explorer"); }
