#include "yamabico_rl/ros/quantizer_ros.h"

#include <visualization_msgs/MarkerArray.h>

#include <pluginlib/class_list_macros.hpp>

#include <bitset>
#include <cmath>
#include <limits>

#include "yamabico_rl/learning/policy.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/wrapper_nodelet.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sonar/som_file.h"

namespace yamabico_rl {

std::string howToMakeAMap(const std::string& path) {
  const std::string out = path.empty() ? "config/som_map.txt" : path;
  return "make one from exploration data with `./yamabico explore --steps 100000 --out exploration.csv` then "
         "`./yamabico som train --data exploration.csv --out " + out + "` (or --data a rosbag of the sonar "
         "topic), and pass it as ~map_file";
}

QuantizerRos::QuantizerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh), nh_priv_(nh_priv), diagnostics_(nh, nh_priv, "sonar_quantizer") {
  ros_params::load(nh_priv_, cfg_);
  if (!cfg_.policy.empty()) {
    if (!cfg_.map_file.empty()) {
      throw ParamError("parameters '" + nh_priv_.resolveName("policy") + "' and '" + nh_priv_.resolveName("map_file") +
                       "' are both set: give the policy (its map is run) or a map file, not both");
    }
    cfg_.map_file = learning::policyMapFile(cfg_.policy);
  }
  if (cfg_.map_file.empty())
    throw ParamError("parameter '" + nh_priv_.resolveName("map_file") + "' is not set: it names the Kohonen map; " +
                     howToMakeAMap(""));
  sonar::SomExpectation expect;
  expect.nodes = cfg_.expected_nodes;
  sonar::SomFileInfo info;
  sonar::KohonenMap map = [&] {
    try {
      return sonar::loadSomMap(cfg_.map_file, expect, &info);
    } catch (const sonar::SomFileError& e) {
      throw sonar::SomFileError(std::string(e.what()) + "; " + howToMakeAMap(cfg_.map_file));
    }
  }();
  if (map.nodeCount() + sonar::kNearCodes > std::numeric_limits<int16_t>::max())
    throw sonar::SomFileError("SOM map '" + cfg_.map_file + "' has " + std::to_string(map.nodeCount()) +
                              " nodes: too many for yamabico_rl/SonarState (at most 32639)");
  quantizer_ = std::make_unique<sonar::SonarQuantizer>(std::move(map), cfg_.quantizer);
  const sonar::KohonenMap& m = quantizer_->map();
  ROS_INFO("sonar_quantizer: map '%s': %dx%d %s, %d nodes, max range %.3f m, trained on %llu samples "
           "(quantization error %.4f); %d sonar states, D_T = %.3f m",
           cfg_.map_file.c_str(), m.cols(), m.rows(), sonar::topologyName(m.topology()), m.nodeCount(), m.maxRange(),
           static_cast<unsigned long long>(info.samples), info.quantization_error, quantizer_->stateCount(),
           cfg_.quantizer.near_threshold);
  if (info.near_threshold > 0.0 && std::abs(info.near_threshold - cfg_.quantizer.near_threshold) > 1e-9)
    ROS_WARN("sonar_quantizer: the map was trained with D_T = %.3f m, the node uses %.3f m", info.near_threshold,
             cfg_.quantizer.near_threshold);

  pub_ = nh_.advertise<SonarState>(names::kSonarState, 10);
  zone_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(names::kSonarZoneMarkers, 2);

  freq_min_ = cfg_.min_rate;
  freq_max_ = cfg_.max_rate;
  input_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&freq_min_, &freq_max_, 0.1, 10), "sonar input rate");
  diagnostics_.updater().add(*input_rate_);
  diagnostics_.updater().add("sonar quantizer", this, &QuantizerRos::diagnose);
  // Wall-clock reports, so that a stopped input (or a stopped /clock) still shows up.
  // Last: in a nodelet manager a callback may run on another thread as soon as this returns.
  sub_ = nh_.subscribe(names::kSonar, 10, &QuantizerRos::onSonar, this);
}

void QuantizerRos::onSonar(const SonarArray::ConstPtr& msg) {
  input_rate_->tick();
  std::array<double, sonar::kFrontSonars> ranges;
  if (!frontRanges(*msg, cfg_.quantizer.first_sonar, ranges)) {
    ++total_.dropped;
    ++window_.dropped;
    ROS_WARN_THROTTLE(1.0, "sonar_quantizer: dropped a sonar array with %zu ranges: sonars %d..%d are needed",
                      msg->ranges.size(), cfg_.quantizer.first_sonar, cfg_.quantizer.first_sonar + sonar::kFrontSonars - 1);
    return;
  }
  const sonar::SonarState s = quantizer_->quantize(ranges);
  const sonar::Readings used =
      sonar::applyReadingRules(ranges.data(), cfg_.quantizer.near_threshold, quantizer_->map().maxRange());
  pub_.publish(toMsg(s, used.used, quantizer_->stateCount(), msg->header));
  if (zone_pub_.getNumSubscribers() > 0) publishZoneMarkers(*msg, used);

  const auto invalid = static_cast<std::uint64_t>(std::bitset<8>(s.invalid_mask).count());
  const auto clamped = static_cast<std::uint64_t>(std::bitset<8>(s.clamped_mask).count());
  const bool mismatch = msg->max_range > 0.0f && std::abs(msg->max_range - quantizer_->map().maxRange()) > 1e-3;
  last_input_max_range_ = msg->max_range;
  for (Counts* c : {&total_, &window_}) {
    ++c->arrays;
    if (s.zone == sonar::Zone::kNear) ++c->near;
    c->invalid_readings += invalid;
    if (invalid) ++c->invalid_arrays;
    c->clamped_readings += clamped;
    if (mismatch) ++c->range_mismatch;
  }
  if (invalid)
    ROS_WARN_THROTTLE(1.0, "sonar_quantizer: invalid reading (NaN or negative) on front sonars mask 0x%02x: "
                      "taken as occupied (near zone), see docs/SOM.md", s.invalid_mask);
  if (mismatch)
    ROS_WARN_THROTTLE(10.0, "sonar_quantizer: the sonar reports max_range %.3f m, the map was trained for %.3f m",
                      msg->max_range, quantizer_->map().maxRange());
}

void QuantizerRos::publishZoneMarkers(const SonarArray& msg, const sonar::Readings& used) {
  const double r = cfg_.quantizer.near_threshold;
  const double half = 0.5 * (msg.field_of_view > 0.0f ? msg.field_of_view : 0.5236);
  constexpr int kSegments = 6;
  visualization_msgs::MarkerArray out;
  for (int i = 0; i < sonar::kFrontSonars; ++i) {
    visualization_msgs::Marker m;
    m.header.stamp = msg.header.stamp;
    m.header.frame_id = std::string(names::kSonarFramePrefix) + std::to_string(cfg_.quantizer.first_sonar + i);
    m.ns = "near_zone";
    m.id = i;
    m.type = visualization_msgs::Marker::TRIANGLE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    const bool occupied = (used.occupied >> i) & 1u;
    m.color.r = occupied ? 0.95f : 0.2f;
    m.color.g = occupied ? 0.15f : 0.8f;
    m.color.b = 0.2f;
    m.color.a = occupied ? 0.7f : 0.3f;
    for (int k = 0; k < kSegments; ++k) {
      const double a0 = -half + 2.0 * half * k / kSegments, a1 = -half + 2.0 * half * (k + 1) / kSegments;
      geometry_msgs::Point o, p0, p1;
      p0.x = r * std::cos(a0);
      p0.y = r * std::sin(a0);
      p1.x = r * std::cos(a1);
      p1.y = r * std::sin(a1);
      m.points.push_back(o);
      m.points.push_back(p0);
      m.points.push_back(p1);
    }
    out.markers.push_back(m);
  }
  zone_pub_.publish(out);
}

void QuantizerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  auto share = [](std::uint64_t part, std::uint64_t all) { return all ? 100.0 * part / all : 0.0; };
  if (window_.dropped || window_.invalid_arrays || window_.range_mismatch) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 window_.dropped ? "dropping malformed sonar arrays"
                 : window_.invalid_arrays ? "invalid sonar readings (taken as occupied)"
                                          : "sonar max_range differs from the map's");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "quantizing");
  }
  stat.add("map file", cfg_.map_file);
  stat.add("map nodes", quantizer_->map().nodeCount());
  stat.add("sonar states", quantizer_->stateCount());
  stat.add("near threshold D_T [m]", cfg_.quantizer.near_threshold);
  stat.add("arrays (total)", total_.arrays);
  stat.add("near-zone share [%] (since last report)", share(window_.near, window_.arrays));
  stat.add("near-zone share [%] (total)", share(total_.near, total_.arrays));
  stat.add("invalid readings (since last report)", window_.invalid_readings);
  stat.add("invalid readings (total)", total_.invalid_readings);
  stat.add("clamped readings (total)", total_.clamped_readings);
  stat.add("dropped arrays (total)", total_.dropped);
  stat.add("input max_range [m]", last_input_max_range_);
  window_ = Counts();
}

/** @brief Nodelet version of the node (same parameters and topics). */
class SonarQuantizerNodelet : public WrapperNodelet<QuantizerRos> {};

}  // namespace yamabico_rl

PLUGINLIB_EXPORT_CLASS(yamabico_rl::SonarQuantizerNodelet, nodelet::Nodelet)
