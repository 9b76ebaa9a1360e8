#pragma once
/**
 * @file camera_ros.h
 * @brief The `camera` node of the robot: frames from a V4L device, a video file, a folder of images or
 * one image (camera/frame_source.h) published as camera/image_raw with camera/camera_info, and what
 * happens when the frames stop said on /diagnostics. A thin wrapper over camera::FrameSource.
 *
 * Topics (relative, remap as needed):
 *  - out `camera/image_raw` (sensor_msgs/Image via image_transport): bgr8 (or rgb8, `~encoding`);
 *    a grey source goes out as mono8, which the tracker refuses saying why
 *  - out `camera/camera_info` (sensor_msgs/CameraInfo): the calibration at `~camera_info_url`
 *    (camera_info_manager; `~set_camera_info` stores a new one), or, without one, the nominal pinhole
 *    of `~hfov_deg` (principal point in the middle, no distortion), as the simulator publishes
 *  - out `/diagnostics`: published rate (expected `~rate`), frames, read failures, reopen attempts,
 *    seconds since the last frame; ERROR "no frame from device ... for N s" when a device stops
 *    (it is reopened every `~reopen_period`), WARN "end of ..." when a file or folder without `~loop`
 *    has run out. Downstream the tracker reports "no image ... for N s" and q_policy stops the robot
 *    (its deadline accounting: on_missing_state).
 * Devices are read on their own thread as fast as they deliver (the latest frame is published at
 * `~rate`, never one queued for seconds); files and folders are read one frame per period.
 * Private parameters: CameraConfig below (config/camera.yaml documents each).
 */
#include <camera_info_manager/camera_info_manager.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "yamabico_rl/camera/frame_source.h"
#include "yamabico_rl/ros/diagnostics.h"

namespace yamabico_rl {

/** @brief The camera node's parameters (config/camera.yaml). */
struct CameraConfig {
  std::string source = "/dev/video0";  //!< /dev/videoN or N, a video file, a folder of images, an image
  double rate = 5.0;                   //!< [Hz] frames published: the pace of files and folders, at most this for devices
  bool loop = true;                    //!< files and folders: start again at the end (false: stop, as a camera can)
  int width = 0;                       //!< [px] device: requested width (0: the device's default)
  int height = 0;                      //!< [px] device: requested height (0: the device's default)
  double device_fps = 0.0;             //!< [Hz] device: requested frame rate (0: the device's default)
  std::string fourcc;                  //!< device: requested pixel format, e.g. MJPG or YUYV (empty: default)
  std::string encoding = "bgr8";       //!< bgr8 or rgb8: what colour frames are published as
  std::string frame_id = "camera_optical_frame";  //!< header.frame_id (REP-103 optical frame)
  std::string camera_name = "camera";  //!< camera_info_manager's name (must match the calibration file's)
  std::string camera_info_url;         //!< calibration (file:///path.yaml, package://...); empty: nominal pinhole
  double hfov_deg = 60.0;              //!< [deg] horizontal field of view of the nominal pinhole (the paper's 60)
  double timeout = 1.0;                //!< [s] device: no frame for this long is reported as an ERROR
  double reopen_period = 1.0;          //!< [s] device: between attempts to open it again

  template <class V>
  void visit(V& v) {
    v("source", source, 0, 0, "/dev/videoN or N, a video file, a folder of images, an image");
    v("rate", rate, 0.1, 120.0, "[Hz] frames published");
    v("loop", loop, 0, 1, "files and folders: start again at the end");
    v("width", width, 0, 8192, "[px] device: requested width, 0 = default");
    v("height", height, 0, 8192, "[px] device: requested height, 0 = default");
    v("device_fps", device_fps, 0.0, 240.0, "[Hz] device: requested frame rate, 0 = default");
    v("fourcc", fourcc, 0, 0, "device: requested pixel format (MJPG, YUYV), empty = default");
    v("encoding", encoding, 0, 0, "bgr8 or rgb8");
    v("frame_id", frame_id, 0, 0, "header.frame_id of the images");
    v("camera_name", camera_name, 0, 0, "camera_info_manager's camera name");
    v("camera_info_url", camera_info_url, 0, 0, "calibration URL; empty = nominal pinhole of hfov_deg");
    v("hfov_deg", hfov_deg, 1.0, 179.0, "[deg] horizontal field of view of the nominal pinhole");
    v("timeout", timeout, 0.05, 60.0, "[s] device: no frame for this long is an error");
    v("reopen_period", reopen_period, 0.05, 60.0, "[s] device: between attempts to open it again");
  }
  /** @brief Ranges, encoding and fourcc; throws ParamError naming the parameter. */
  void check();
};

class CameraRos {
 public:
  /**
   * @brief Reads and checks the parameters, opens the source (a file or folder that cannot be opened
   * throws; a device that cannot is retried, with an ERROR on /diagnostics), starts publishing.
   */
  CameraRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv);
  ~CameraRos();
  CameraRos(const CameraRos&) = delete;
  CameraRos& operator=(const CameraRos&) = delete;

 private:
  void onTimer(const ros::WallTimerEvent&);
  void readDevice();  // the device thread
  void publish(const cv::Mat& frame, const ros::Time& stamp);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  sensor_msgs::CameraInfo infoFor(int width, int height, const std_msgs::Header& header);

  ros::NodeHandle nh_, nh_priv_;
  CameraConfig config_;
  std::unique_ptr<camera::FrameSource> source_;
  camera::SourceKind kind_;
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher pub_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager_;
  NodeDiagnostics diagnostics_;
  double min_rate_ = 0.0, max_rate_ = 0.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> rate_status_;
  ros::WallTimer timer_;

  std::thread reader_;
  std::atomic<bool> running_{true};
  std::mutex mutex_;  // everything below (the device thread writes the latest frame)
  cv::Mat latest_;
  ros::Time latest_stamp_;
  bool latest_new_ = false;
  bool ended_ = false;
  bool device_open_ = false;
  std::string last_error_;
  std::string description_;  // the source's describe(), for the diagnostics
  ros::WallTime last_frame_wall_, started_wall_;
  long long published_ = 0, failures_ = 0, reopens_ = 0;
  int width_ = 0, height_ = 0;
  std::string info_kind_ = "none yet";
  bool warned_info_size_ = false;
};

}  // namespace yamabico_rl
