#pragma once
/**
 * @file conversions.h
 * @brief Conversions between core types and ROS messages, in one place, so that the core never
 * sees a message type.
 */
#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/PolicyStatus.h"
#include "yamabico_rl/Scenario.h"
#include "yamabico_rl/SonarArray.h"
#include "yamabico_rl/SonarState.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/learning/online_agent.h"
#include "yamabico_rl/sim/camera_model.h"
#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sim/types.h"
#include "yamabico_rl/vision/blob_tracker.h"

namespace yamabico_rl {

Scenario toMsg(const sim::Scenario& s);
/** @brief Throws std::invalid_argument on an unknown obstacle shape. */
sim::Scenario fromMsg(const Scenario& m);

/**
 * @brief A scenario from a service request, checked: returns false with `error` saying why when the
 * shape is unknown or the scenario overlaps or leaves the field (the ~set_scenario services).
 */
bool scenarioFromRequest(const Scenario& m, const sim::SimConfig& config, sim::Scenario& out, std::string& error);

/** @brief Pinhole camera info (no distortion) for the simulator's camera. */
sensor_msgs::CameraInfo cameraInfo(const sim::CameraIntrinsics& k, const std_msgs::Header& header);

/**
 * @brief The motors' state for rviz (topic motors/marker): disabled, a red "MOTORS OFF" text over
 * @p frame (the robot's base frame); enabled, a DELETE of that marker.
 */
visualization_msgs::Marker motorsMarker(bool enabled, const std::string& frame, const ros::Time& t);

/** @brief Markers of the field (floor, walls), the target and the obstacle, in the map frame. */
visualization_msgs::MarkerArray worldMarkers(const sim::SimConfig& c, const sim::Scenario& s, const ros::Time& t);

/** @brief The message of a quantized state; @p header is the input's. */
SonarState toMsg(const sonar::SonarState& s, const std::array<double, sonar::kFrontSonars>& used,
                 int state_count, const std_msgs::Header& header);

/** @brief The 7 front readings [m] of an array, or false when it holds too few ranges. */
bool frontRanges(const SonarArray& msg, int first_sonar, std::array<double, sonar::kFrontSonars>& out);

/** @brief The tracker's observation of a detection and its vision state; @p header is the image's. */
TargetObservation toObservationMsg(const vision::Detection& d, int state, const std_msgs::Header& header);

/** @brief A ROS time as the agent's integer nanoseconds, and back. */
inline learning::Stamp toStamp(const ros::Time& t) { return static_cast<learning::Stamp>(t.toNSec()); }
inline ros::Time toRosTime(learning::Stamp s) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(s < 0 ? 0 : s));
  return t;
}

/** @brief The tracker's observation, the quantizer's state and an episode event as q_policy's agent reads them. */
learning::VisionInput toVisionInput(const TargetObservation& m);
learning::SonarInput toSonarInput(const SonarState& m);
learning::EpisodeInput toEpisodeInput(const EpisodeEvent& m);

/** @brief q_policy's status of one step (yamabico_rl/PolicyStatus): the state, the action, its values, the log. */
PolicyStatus toStatusMsg(const learning::AgentStep& st, const learning::OnlineAgent& agent, const std::string& mode);
/** @brief q_policy's rviz text of one step, @p height [m] above base_link: state, action, values, success rate. */
visualization_msgs::Marker policyMarker(const learning::AgentStep& st, const learning::OnlineAgent& agent,
                                        const std::string& mode, double height);

}  // namespace yamabico_rl
