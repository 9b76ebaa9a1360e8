#pragma once
/**
 * @file tracker_ros.h
 * @brief The target_tracker node (and nodelet): camera image in, target observation and vision
 * state out. A thin wrapper over vision::BlobTracker and vision::VisionState.
 *
 * Topics (relative, remap as needed):
 *  - in  `camera/image_raw` (sensor_msgs/Image via image_transport; bgr8 or rgb8 as they are;
 *    yuv422 / yuyv / bgra8 / rgba8 converted; mono, Bayer and the rest dropped with a throttled error
 *    saying why, see vision/image_input.h)
 *  - in  `episode` (yamabico_rl/EpisodeEvent): each event resets the lost-side memory, as the
 *    in-process trainer does at the start of each episode
 *  - out `target/observation` (yamabico_rl/TargetObservation), header = the image's header
 *  - out `target/debug_image` (sensor_msgs/Image, bgr8): blob, box, centroid and state drawn;
 *    computed only while someone subscribes
 *  - out `/diagnostics`: input rate, processing time, frames without the target, dropped frames and
 *    why the last one was, seconds since the last image (WARN "no image on ... for N s" when the
 *    camera stops)
 * Private parameters: every key of config/tracker.yaml (also dynamic_reconfigure), plus
 * `queue_size` (image queue, default 5), `min_rate` / `max_rate` [Hz] (expected input rate for the
 * diagnostics, default 1 and 100), `image_transport` (transport hint, default raw), `save_config_to`
 * (file ~save_config writes, default empty: the service refuses).
 * Services: `~reset_memory` (std_srvs/Empty) forgets where the target was last seen;
 * `~save_config` (std_srvs/Trigger) writes the parameters in effect (after dynamic_reconfigure, e.g.
 * a colour box tuned in rqt_reconfigure) to `~save_config_to` in config/tracker.yaml's layout.
 */
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>

#include "yamabico_rl/EpisodeEvent.h"
#include "yamabico_rl/TargetObservation.h"
#include "yamabico_rl/TrackerConfig.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/diagnostics.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/tracker_config.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {

namespace names {
constexpr const char* kTargetDebugImage = "target/debug_image";  //!< sensor_msgs/Image, bgr8
}  // namespace names

/** @brief The core config from a dynamic_reconfigure config, by name; throws ParamError on a name it lacks. */
vision::TrackerConfig fromReconfigure(const yamabico_rl::TrackerConfig& dr);
/** @brief The dynamic_reconfigure config holding the core config's values, by name. */
yamabico_rl::TrackerConfig toReconfigure(const vision::TrackerConfig& c);

class TrackerRos {
 public:
  /**
   * @brief Reads, checks and logs the parameters, then subscribes and advertises.
   * @throws yamabico_rl::ParamError naming the first bad or unknown parameter.
   */
  TrackerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);

 private:
  using ReconfigureServer = dynamic_reconfigure::Server<yamabico_rl::TrackerConfig>;

  void imageCallback(const sensor_msgs::ImageConstPtr& msg);
  void episodeCallback(const EpisodeEventConstPtr& msg);
  bool resetMemory(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool saveConfig(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  void reconfigure(yamabico_rl::TrackerConfig& dr, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, nh_priv_;
  std::mutex mutex_;  // tracker_, state_, config_ and the statistics (image, reconfigure and timer callbacks)
  vision::TrackerConfig config_;
  vision::BlobTracker tracker_;
  vision::VisionState state_;

  image_transport::ImageTransport it_;
  image_transport::Subscriber image_sub_;
  image_transport::Publisher debug_pub_;
  ros::Publisher observation_pub_;
  ros::Subscriber episode_sub_;
  ros::ServiceServer reset_srv_, save_srv_;
  std::string save_config_to_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;

  NodeDiagnostics diagnostics_;
  double min_rate_ = 1.0, max_rate_ = 100.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
  cv::Mat debug_image_;
  cv::Mat converted_;  // the last image converted to bgr8 (yuv422, bgra8, ...)
  std::string last_drop_reason_;
  ros::WallTime last_image_wall_;

  // Statistics since the last diagnostics report, and totals.
  uint64_t frames_ = 0, frames_unseen_ = 0, frames_dropped_ = 0;
  uint64_t window_frames_ = 0, window_unseen_ = 0, window_pieces_ = 0;
  double window_time_sum_ = 0.0, window_time_max_ = 0.0;
};

}  // namespace yamabico_rl
