#pragma once
/**
 * @file names.h
 * @brief Default topic names and frame ids of every node; expected to be remapped as needed.
 * Topics are relative (namespaces come from launch files); frames have no leading slash (REP-105).
 */
namespace yamabico_rl {
namespace names {

// Topics
constexpr const char* kWheelCmd = "wheel_cmd";              //!< yamabico_rl/WheelCommand, policy -> base
constexpr const char* kSonar = "sonar";                     //!< yamabico_rl/SonarArray, all 12 sonars
constexpr const char* kSonarRangePrefix = "sonar/range_";   //!< sensor_msgs/Range per sonar: sonar/range_0 ...
constexpr const char* kCameraImage = "camera/image_raw";    //!< sensor_msgs/Image
constexpr const char* kCameraInfo = "camera/camera_info";   //!< sensor_msgs/CameraInfo
constexpr const char* kOdom = "odom";                       //!< nav_msgs/Odometry, odom -> base_link
constexpr const char* kGroundTruth = "ground_truth";        //!< nav_msgs/Odometry, map -> base_link
constexpr const char* kWorldMarkers = "world_markers";      //!< visualization_msgs/MarkerArray
constexpr const char* kEpisode = "episode";                 //!< yamabico_rl/EpisodeEvent
constexpr const char* kScenario = "scenario";               //!< yamabico_rl/Scenario, latched, current one
constexpr const char* kTargetObservation = "target/observation";
constexpr const char* kSonarState = "sonar/state";
constexpr const char* kSonarZoneMarkers = "sonar/zone_markers";  //!< visualization_msgs/MarkerArray: the near zone per front sonar
constexpr const char* kMotorsMarker = "motors/marker";      //!< visualization_msgs/Marker, latched: "MOTORS OFF" over the robot

// Services (private to the simulator node)
constexpr const char* kResetRandom = "reset_random";        //!< yamabico_rl/ResetRandom
constexpr const char* kSetScenario = "set_scenario";        //!< yamabico_rl/SetScenario

// Services (private to yamabico_base and yamabico_sim): a person switches the motors off and on
constexpr const char* kEnableMotors = "enable_motors";      //!< std_srvs/Trigger
constexpr const char* kDisableMotors = "disable_motors";    //!< std_srvs/Trigger

// Frames
constexpr const char* kMapFrame = "map";
constexpr const char* kOdomFrame = "odom";
constexpr const char* kBaseFrame = "base_link";
constexpr const char* kCameraFrame = "camera_link";               //!< x forward, z up (body convention)
constexpr const char* kCameraOpticalFrame = "camera_optical_frame"; //!< z forward, x right, y down
constexpr const char* kSonarFramePrefix = "sonar_";               //!< sonar_0 ... sonar_11, x along the beam

}  // namespace names
}  // namespace yamabico_rl
