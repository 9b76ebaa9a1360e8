#include "yamabico_rl/ros/camera_ros.h"

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/sim/camera_model.h"

namespace yamabico_rl {

void CameraConfig::check() {
  checkParams(*this);
  if (encoding != "bgr8" && encoding != "rgb8") {
    throw ParamError("parameter 'encoding' = '" + encoding + "' must be 'bgr8' or 'rgb8'");
  }
  if (!fourcc.empty() && fourcc.size() != 4) {
    throw ParamError("parameter 'fourcc' = '" + fourcc + "' must be four characters (MJPG, YUYV) or empty");
  }
  if (source.empty()) throw ParamError("parameter 'source' is empty: a device, a video file, a folder or an image");
}

namespace {
CameraConfig loadConfig(ros::NodeHandle& nh_priv) {
  CameraConfig c;
  ros_params::load(nh_priv, c);
  c.check();
  return c;
}

std::string secondsText(double s) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << s;
  return os.str();
}
}  // namespace

CameraRos::CameraRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh),
      nh_priv_(nh_priv),
      config_(loadConfig(nh_priv)),
      it_(nh),
      diagnostics_(nh, nh_priv, config_.source) {
  camera::FrameSourceOptions o;
  o.source = config_.source;
  o.loop = config_.loop;
  o.width = config_.width;
  o.height = config_.height;
  o.fps = config_.device_fps;
  o.fourcc = config_.fourcc;
  kind_ = camera::classifySource(o.source);
  started_wall_ = ros::WallTime::now();
  try {
    source_ = std::make_unique<camera::FrameSource>(o);
    device_open_ = true;
    description_ = source_->describe();
  } catch (const std::runtime_error& e) {
    if (kind_ != camera::SourceKind::Device) throw;  // a wrong path: stop here, saying so
    // A device may be plugged in later (or come back after a reset): keep trying, and say so.
    last_error_ = e.what();
    ROS_ERROR("%s: %s; trying again every %.1f s", nh_priv_.getNamespace().c_str(), e.what(), config_.reopen_period);
  }

  info_manager_ = std::make_unique<camera_info_manager::CameraInfoManager>(nh_priv_, config_.camera_name);
  if (!config_.camera_info_url.empty()) {
    if (!info_manager_->validateURL(config_.camera_info_url)) {
      throw ParamError("parameter '" + nh_priv_.resolveName("camera_info_url") + "' = '" + config_.camera_info_url +
                       "' is not a camera_info URL (file:///path.yaml or package://pkg/path.yaml)");
    }
    if (!info_manager_->loadCameraInfo(config_.camera_info_url)) {
      throw ParamError("cannot load the camera calibration '" + config_.camera_info_url + "'");
    }
  }
  pub_ = it_.advertiseCamera(names::kCameraImage, 1);

  min_rate_ = 0.8 * config_.rate;
  max_rate_ = 1.2 * config_.rate;
  rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10), "published rate");
  diagnostics_.updater().add(*rate_status_);
  diagnostics_.updater().add("camera", this, &CameraRos::diagnose);

  if (kind_ == camera::SourceKind::Device) reader_ = std::thread(&CameraRos::readDevice, this);
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / config_.rate), &CameraRos::onTimer, this);
  ROS_INFO("%s: %s -> %s at %g Hz (%s, frame %s, camera_info %s)", nh_priv_.getNamespace().c_str(),
           description_.empty() ? config_.source.c_str() : description_.c_str(),
           nh_.resolveName(names::kCameraImage).c_str(),
           config_.rate, config_.encoding.c_str(), config_.frame_id.c_str(),
           config_.camera_info_url.empty() ? "nominal" : config_.camera_info_url.c_str());
}

CameraRos::~CameraRos() {
  running_ = false;
  if (reader_.joinable()) reader_.join();
}

void CameraRos::readDevice() {
  // This thread alone uses source_ (a device's); what the diagnostics show goes through mutex_.
  cv::Mat frame;
  bool open = device_open_;
  while (running_) {
    if (!open) {
      // Not open (yet, or again): try every reopen_period, in small steps so that shutdown is prompt.
      std::string error;
      try {
        if (!source_) {
          camera::FrameSourceOptions o;
          o.source = config_.source;
          o.width = config_.width;
          o.height = config_.height;
          o.fps = config_.device_fps;
          o.fourcc = config_.fourcc;
          source_ = std::make_unique<camera::FrameSource>(o);
          open = true;
        } else {
          open = source_->reopen();
          if (!open) error = source_->lastError();
        }
      } catch (const std::runtime_error& e) {
        error = e.what();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++reopens_;
        device_open_ = open;
        if (open) {
          description_ = source_->describe();
          ROS_INFO("%s: opened %s", nh_priv_.getNamespace().c_str(), description_.c_str());
        } else {
          last_error_ = error;
        }
      }
      if (!open) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.reopen_period);
        while (running_ && std::chrono::steady_clock::now() < until) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
      continue;
    }
    const camera::FrameSource::Read r = source_->read(frame);
    std::lock_guard<std::mutex> lock(mutex_);
    if (r == camera::FrameSource::Read::Frame) {
      frame.copyTo(latest_);
      latest_stamp_ = ros::Time::now();
      latest_new_ = true;
      last_frame_wall_ = ros::WallTime::now();
      description_ = source_->describe();
      continue;
    }
    ++failures_;
    last_error_ = source_->lastError();
    const double since = (ros::WallTime::now() - (last_frame_wall_.isZero() ? started_wall_ : last_frame_wall_)).toSec();
    if (since >= config_.timeout) {
      ROS_ERROR_THROTTLE(5.0, "%s: no frame from %s for %.1f s (%s): reopening", nh_priv_.getNamespace().c_str(),
                         config_.source.c_str(), since, last_error_.c_str());
      device_open_ = open = false;
    }
  }
}

void CameraRos::onTimer(const ros::WallTimerEvent&) {
  cv::Mat frame;
  ros::Time stamp;
  if (kind_ == camera::SourceKind::Device) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!latest_new_) return;
    latest_new_ = false;
    frame = latest_.clone();
    stamp = latest_stamp_;
  } else {
    if (ended_) return;
    const camera::FrameSource::Read r = source_->read(frame);
    std::lock_guard<std::mutex> lock(mutex_);
    description_ = source_->describe();
    if (r == camera::FrameSource::Read::End) {
      ended_ = true;
      ROS_WARN("%s: end of %s (loop is off): no more frames", nh_priv_.getNamespace().c_str(), description_.c_str());
      return;
    }
    if (r == camera::FrameSource::Read::Failed) {
      ++failures_;
      last_error_ = source_->lastError();
      ROS_ERROR_THROTTLE(5.0, "%s: %s", nh_priv_.getNamespace().c_str(), last_error_.c_str());
      return;
    }
    stamp = ros::Time::now();
    last_frame_wall_ = ros::WallTime::now();
  }
  publish(frame, stamp);
}

sensor_msgs::CameraInfo CameraRos::infoFor(int width, int height, const std_msgs::Header& header) {
  if (info_manager_->isCalibrated()) {
    sensor_msgs::CameraInfo info = info_manager_->getCameraInfo();
    if (static_cast<int>(info.width) == width && static_cast<int>(info.height) == height) {
      info.header = header;
      info_kind_ = "calibrated (" + config_.camera_info_url + ")";
      return info;
    }
    if (!warned_info_size_) {
      ROS_WARN("%s: the calibration is for %ux%u, the frames are %dx%d: publishing the nominal pinhole instead",
               nh_priv_.getNamespace().c_str(), info.width, info.height, width, height);
      warned_info_size_ = true;
    }
  }
  sim::CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * config_.hfov_deg * M_PI / 180.0);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  info_kind_ = "nominal pinhole, hfov " + secondsText(config_.hfov_deg) + " deg";
  return cameraInfo(k, header);
}

void CameraRos::publish(const cv::Mat& frame, const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = config_.frame_id;
  std::string encoding;
  cv::Mat out = frame;
  switch (frame.channels()) {
    case 1: encoding = "mono8"; break;
    case 4: encoding = "bgra8"; break;
    default:
      encoding = config_.encoding;
      if (encoding == "rgb8") cv::cvtColor(frame, out, cv::COLOR_BGR2RGB);
  }
  sensor_msgs::ImagePtr msg = cv_bridge::CvImage(header, encoding, out).toImageMsg();
  sensor_msgs::CameraInfoPtr info = boost::make_shared<sensor_msgs::CameraInfo>(infoFor(frame.cols, frame.rows, header));
  pub_.publish(msg, info);
  rate_status_->tick();
  std::lock_guard<std::mutex> lock(mutex_);
  ++published_;
  width_ = frame.cols;
  height_ = frame.rows;
}

void CameraRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const double since = (now - (last_frame_wall_.isZero() ? started_wall_ : last_frame_wall_)).toSec();
  const std::string what = description_.empty() ? config_.source : description_;
  if (ended_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "end of " + what + " (loop is off): no more frames");
  } else if (kind_ == camera::SourceKind::Device && (!device_open_ || since >= config_.timeout)) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                 "no frame from device " + config_.source + " for " + secondsText(since) + " s (" + last_error_ +
                     "): reopening every " + secondsText(config_.reopen_period) + " s");
  } else if (failures_ > 0 && published_ == 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no frame could be read: " + last_error_);
  } else if (published_ == 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no frame yet");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming " + what);
  }
  stat.add("source", config_.source);
  stat.add("kind", camera::sourceKindName(kind_));
  stat.add("frames published", published_);
  stat.add("read failures", failures_);
  stat.add("reopen attempts", reopens_);
  stat.add("last error", last_error_.empty() ? std::string("none") : last_error_);
  stat.add("seconds since the last frame", since);
  stat.add("size", std::to_string(width_) + "x" + std::to_string(height_));
  stat.add("encoding", config_.encoding);
  stat.add("camera_info", info_kind_);
}

}  // namespace yamabico_rl
