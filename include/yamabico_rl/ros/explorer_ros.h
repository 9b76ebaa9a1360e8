#pragma once
/**
 * @file explorer_ros.h
 * @brief Node `yamabico_explorer`: the paper's exploration phase. It drives the robot with random wheel
 * commands (sim::RandomExplorer) and can record the 7 front sonar ranges of every sonar message to a CSV
 * file (sonar::ExplorationRecorder), the exploration data the Kohonen map is trained on.
 *
 * Real-time mode: one command per control period on a timer; the period is the simulator's control_period,
 * read from the simulator's configuration file (~sim_config, config/sim.yaml: the one place it is set).
 * Lockstep mode (~lockstep): one command per sonar message, so the simulator advances exactly as fast as this
 * node answers.
 *
 * The recording is written one whole row at a time and flushed, so a node killed mid-run leaves a file of
 * complete rows. A failed write (disk full, an I/O error) stops the node with status 1 and a message naming
 * the file and the rows in it; the file is cut back to the last complete row. An existing recording of the
 * same sonars is continued, never emptied: a node respawned by roslaunch goes on where it stopped.
 *
 * Topics: in `sonar` (yamabico_rl/SonarArray), `episode` (yamabico_rl/EpisodeEvent: a new episode restarts the
 * held command); out `wheel_cmd` (yamabico_rl/WheelCommand); /diagnostics (commands, messages, rows).
 * Private parameters: config/explorer.yaml documents each.
 */
#include <ros/ros.h>

#include <cstdint>
#include <memory>
#include <string>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/ros/diagnostics.h"
#include "yamabico_rl/sim/explorer.h"
#include "yamabico_rl/sonar/exploration_data.h"

namespace yamabico_rl {

/** @brief The node's parameters (config/explorer.yaml documents each). */
struct ExplorerRosConfig {
  sim::ExplorerConfig explorer;
  bool lockstep = false;     //!< one command per sonar message (else one per control period)
  std::string sim_config;    //!< real-time mode: the simulator's sim.yaml (its control_period)
  int seed = 1;              //!< seeds the random commands
  std::string record_csv;    //!< write the front sonar ranges of every sonar message here; empty: no recording
  int front_sonars = 7;      //!< sonars 0..n-1 are recorded

  template <class V>
  void visit(V& v) {
    explorer.visit(v);
    v("lockstep", lockstep, 0, 1, "one command per sonar message");
    v("sim_config", sim_config, 0, 0, "real time: the simulator's sim.yaml, whose control_period paces the commands");
    v("seed", seed, 0, 2147483647, "random seed");
    v("record_csv", record_csv, 0, 0, "write the front sonar ranges of every message here");
    v("front_sonars", front_sonars, 1, 64, "how many sonars (0..n-1) to record");
  }
};

class ExplorerRos {
 public:
  /** @brief Reads and checks the parameters, opens the recording; throws ParamError or sonar::DataError. */
  ExplorerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  /** @brief 1 after a failed write of the recording (the node has shut ROS down), else 0. */
  int exitStatus() const { return failed_ ? 1 : 0; }

 private:
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void send(const ros::Time& stamp);
  void record(const SonarArray& msg);
  void onSonar(const SonarArray::ConstPtr& msg);
  void onEpisode(const EpisodeEvent::ConstPtr&);

  ExplorerRosConfig cfg_;
  sim::RandomExplorer explorer_;
  std::unique_ptr<sonar::ExplorationRecorder> recording_;
  bool failed_ = false;
  std::uint64_t short_arrays_ = 0, commands_ = 0, sonar_messages_ = 0, episodes_ = 0;
  NodeDiagnostics diagnostics_;
  ros::Publisher cmd_pub_;
  ros::Subscriber sonar_sub_, episode_sub_;
  ros::Timer timer_;
};

}  // namespace yamabico_rl
