#pragma once
/**
 * @file quantizer_ros.h
 * @brief Node `sonar_quantizer`: the ROS face of sonar::SonarQuantizer (Kohonen map far zone, 7-bit
 * near zone; include/yamabico_rl/sonar/sonar_state.h).
 *
 * Subscribes `sonar` (yamabico_rl/SonarArray), publishes `sonar/state` (yamabico_rl/SonarState) with
 * the header of the array it came from, one state per array. Health on /diagnostics: input rate,
 * share of near-zone states, invalid and clamped readings, dropped arrays.
 *
 * Private parameters: policy or map_file (one of them), expected_nodes, near_threshold, first_sonar,
 * min_rate, max_rate (config/quantizer.yaml documents each). With `policy` the node runs the map that policy
 * directory names (learning::policyMapFile), the one the policy was made with. A missing or bad map stops
 * the node at start-up with a message saying how to make one.
 */
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <cstdint>
#include <memory>
#include <string>

#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/diagnostics.h"
#include "yamabico_rl/sonar/sonar_state.h"

namespace yamabico_rl {

/** @brief Parameters of the node (the zone split's own are sonar::QuantizerConfig). */
struct QuantizerRosConfig {
  std::string policy;          //!< policy directory whose map to run (its commit file names it); or map_file
  std::string map_file;        //!< Kohonen map file (yamabico_som train), when no policy is given
  int expected_nodes = 0;      //!< refuse a map with another node count (96 for the paper's 2464 states); 0 = any
  double min_rate = 1.0;       //!< [Hz] input rate below this is a diagnostics warning
  double max_rate = 1000.0;    //!< [Hz] input rate above this is a diagnostics warning
  sonar::QuantizerConfig quantizer;

  template <class V>
  void visit(V& v) {
    v("policy", policy, 0, 0, "policy directory whose map to run (instead of map_file)");
    v("map_file", map_file, 0, 0, "Kohonen map file (make one with ./yamabico som train), without a policy");
    v("expected_nodes", expected_nodes, 0, 1000000, "required node count of the map, 0 = any");
    v("min_rate", min_rate, 0.0, 1e6, "[Hz] lowest healthy input rate");
    v("max_rate", max_rate, 0.0, 1e6, "[Hz] highest healthy input rate");
    quantizer.visit(v);
  }
};



/** @brief How to make a map, appended to every map loading error. */
std::string howToMakeAMap(const std::string& path);

/** @brief The node: parameters, map, subscription, publication and diagnostics. */
class QuantizerRos {
 public:
  /**
   * @brief Reads the parameters and loads the map.
   * @throws ParamError on a bad parameter, sonar::SomFileError (with howToMakeAMap) on a bad map.
   */
  QuantizerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);

  const sonar::SonarQuantizer& quantizer() const { return *quantizer_; }

 private:
  void onSonar(const SonarArray::ConstPtr& msg);
  /** rviz: each front sonar's near zone (radius D_T) as a wedge, red when occupied, green when free. */
  void publishZoneMarkers(const SonarArray& msg, const sonar::Readings& used);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, nh_priv_;
  QuantizerRosConfig cfg_;
  std::unique_ptr<sonar::SonarQuantizer> quantizer_;
  ros::Subscriber sub_;
  ros::Publisher pub_;
  ros::Publisher zone_pub_;  //!< sonar/zone_markers (visualization_msgs/MarkerArray), only while subscribed
  NodeDiagnostics diagnostics_;
  double freq_min_ = 0.0, freq_max_ = 0.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> input_rate_;

  // Counters: since start and since the last diagnostics report.
  struct Counts {
    std::uint64_t arrays = 0, near = 0, invalid_readings = 0, invalid_arrays = 0, clamped_readings = 0, dropped = 0,
                  range_mismatch = 0;
  };
  Counts total_, window_;
  float last_input_max_range_ = 0.0f;
};

}  // namespace yamabico_rl
