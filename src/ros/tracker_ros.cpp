#include "yamabico_rl/ros/tracker_ros.h"

#include <cv_bridge/cv_bridge.h>
#include <pluginlib/class_list_macros.hpp>

#include <algorithm>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/common/params.h"
#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/ros/conversions.h"
#include "yamabico_rl/ros/names.h"
#include "yamabico_rl/ros/wrapper_nodelet.h"
#include "yamabico_rl/ros/ros_params.h"
#include "yamabico_rl/vision/debug_draw.h"
#include "yamabico_rl/vision/image_input.h"

namespace yamabico_rl {

// ---------------------------------------------------------------------------------------------------------
// dynamic_reconfigure <-> core config, by name (the names are the visit() names)

namespace {

/** Visitor: writes each field into a dynamic_reconfigure::Config message. */
struct ToMessage {
  dynamic_reconfigure::Config& msg;
  void operator()(const std::string& name, int& v, double, double, const char*) {
    dynamic_reconfigure::IntParameter p;
    p.name = name;
    p.value = v;
    msg.ints.push_back(p);
  }
  void operator()(const std::string& name, double& v, double, double, const char*) {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = v;
    msg.doubles.push_back(p);
  }
  void operator()(const std::string& name, std::string& v, double, double, const char*) {
    dynamic_reconfigure::StrParameter p;
    p.name = name;
    p.value = v;
    msg.strs.push_back(p);
  }
};

/** Visitor: reads each field from a dynamic_reconfigure::Config message, counting what it used. */
struct FromMessage {
  const dynamic_reconfigure::Config& msg;
  std::set<std::string> used;
  template <class Vec, class T>
  void take(const Vec& params, const std::string& name, T& v) {
    for (const auto& p : params) {
      if (p.name == name) {
        v = p.value;
        used.insert(name);
        return;
      }
    }
    throw ParamError("dynamic_reconfigure config lacks parameter '" + name + "'");
  }
  void operator()(const std::string& name, int& v, double, double, const char*) { take(msg.ints, name, v); }
  void operator()(const std::string& name, double& v, double, double, const char*) { take(msg.doubles, name, v); }
  void operator()(const std::string& name, std::string& v, double, double, const char*) { take(msg.strs, name, v); }
};

}  // namespace

vision::TrackerConfig fromReconfigure(const yamabico_rl::TrackerConfig& dr) {
  dynamic_reconfigure::Config msg;
  dr.__toMessage__(msg);
  vision::TrackerConfig c;
  FromMessage reader{msg, {}};
  c.visit(reader);
  const size_t total = msg.bools.size() + msg.ints.size() + msg.doubles.size() + msg.strs.size();
  if (reader.used.size() != total) {
    throw ParamError("cfg/Tracker.cfg has a parameter that vision::TrackerConfig does not know");
  }
  return c;
}

yamabico_rl::TrackerConfig toReconfigure(const vision::TrackerConfig& c) {
  dynamic_reconfigure::Config msg;
  vision::TrackerConfig copy = c;
  ToMessage writer{msg};
  copy.visit(writer);
  yamabico_rl::TrackerConfig dr = yamabico_rl::TrackerConfig::__getDefault__();
  if (!dr.__fromMessage__(msg)) {
    throw ParamError("vision::TrackerConfig has a parameter that cfg/Tracker.cfg does not know");
  }
  return dr;
}

// ---------------------------------------------------------------------------------------------------------
// TrackerRos

namespace {
vision::TrackerConfig loadConfig(ros::NodeHandle& nh_priv) {
  vision::TrackerConfig c;
  ros_params::load(nh_priv, c, {"queue_size", "min_rate", "max_rate", "image_transport", "save_config_to"});
  c.check();  // the relations between fields (min <= max, left < right, side names)
  return c;
}
}  // namespace

TrackerRos::TrackerRos(ros::NodeHandle& nh, ros::NodeHandle& nh_priv)
    : nh_(nh),
      nh_priv_(nh_priv),
      config_(loadConfig(nh_priv)),
      tracker_(config_),
      state_(config_.state),
      it_(nh),
      diagnostics_(nh, nh_priv, "camera") {
  int queue_size = 5;
  nh_priv_.param("queue_size", queue_size, queue_size);
  nh_priv_.param("min_rate", min_rate_, min_rate_);
  nh_priv_.param("max_rate", max_rate_, max_rate_);
  if (queue_size < 1 || queue_size > 1000) {
    throw ParamError("parameter '" + nh_priv_.resolveName("queue_size") + "' = " + std::to_string(queue_size) +
                     " is outside its allowed range [1, 1000]");
  }
  if (!(min_rate_ >= 0.0) || !(max_rate_ > min_rate_)) {
    throw ParamError("parameters '" + nh_priv_.resolveName("min_rate") +
                     "' and 'max_rate' must satisfy 0 <= min_rate < max_rate");
  }
  ROS_INFO("%s: queue_size = %d, min_rate = %g Hz, max_rate = %g Hz", nh_priv_.getNamespace().c_str(), queue_size,
           min_rate_, max_rate_);

  observation_pub_ = nh_.advertise<TargetObservation>(names::kTargetObservation, 10);
  debug_pub_ = it_.advertise(names::kTargetDebugImage, 1);
  episode_sub_ = nh_.subscribe(names::kEpisode, 10, &TrackerRos::episodeCallback, this);
  reset_srv_ = nh_priv_.advertiseService("reset_memory", &TrackerRos::resetMemory, this);
  nh_priv_.param("save_config_to", save_config_to_, save_config_to_);
  save_srv_ = nh_priv_.advertiseService("save_config", &TrackerRos::saveConfig, this);

  // Wall-clock reports (NodeDiagnostics): they go on when /clock stops or jumps back (a restarted simulator).
  rate_status_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10), "input rate");
  diagnostics_.updater().add(*rate_status_);
  diagnostics_.updater().add("tracker", this, &TrackerRos::diagnose);

  // The server reads the same private parameters (clamped to the same ranges) and calls
  // reconfigure() once with them; later calls come from rqt_reconfigure / set_parameters.
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, nh_priv_);
  reconfigure_server_->updateConfig(toReconfigure(config_));
  reconfigure_server_->setCallback(
      [this](yamabico_rl::TrackerConfig& dr, uint32_t level) { reconfigure(dr, level); });

  image_sub_ = it_.subscribe(names::kCameraImage, static_cast<uint32_t>(queue_size), &TrackerRos::imageCallback, this,
                             image_transport::TransportHints("raw", ros::TransportHints(), nh_priv_));
  ROS_INFO("%s: tracking the target on '%s' (subsample %d at 640x480), publishing '%s'",
           nh_priv_.getNamespace().c_str(), nh_.resolveName(names::kCameraImage).c_str(),
           tracker_.subsampleFor(640, 480), nh_.resolveName(names::kTargetObservation).c_str());
}

void TrackerRos::reconfigure(yamabico_rl::TrackerConfig& dr, uint32_t /*level*/) {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    vision::TrackerConfig next = fromReconfigure(dr);
    next.check();
    tracker_.setConfig(next);
    state_.setConfig(next.state);
    config_ = next;
    ROS_INFO("%s: reconfigured (hue %d..%d, sat %d..%d, val %d..%d, min_area %g, subsample %d, size_min_row_pixels %d, "
             "merge_gap %g, merge_overlap %g, position %g / %g, size %g / %g, default lost side %s)",
             nh_priv_.getNamespace().c_str(), config_.hue_min, config_.hue_max, config_.sat_min, config_.sat_max,
             config_.val_min, config_.val_max, config_.min_area, config_.subsample, config_.size_min_row_pixels,
             config_.merge_gap, config_.merge_overlap, config_.state.position_left_max,
             config_.state.position_right_min, config_.state.size_medium_min, config_.state.size_large_min,
             config_.state.default_lost_side.c_str());
  } catch (const std::exception& e) {
    ROS_ERROR("%s: reconfiguration refused, keeping the previous values: %s", nh_priv_.getNamespace().c_str(),
              e.what());
    dr = toReconfigure(config_);  // the server publishes what is really in effect
  }
}

void TrackerRos::episodeCallback(const EpisodeEventConstPtr&) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.reset();
}

bool TrackerRos::resetMemory(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_.reset();
  return true;
}

namespace {
/** Visitor: "key: value  # doc" lines, the layout of config/tracker.yaml (loadable by the same readers). */
struct YamlLines {
  std::ostringstream out;
  template <class T>
  void operator()(const std::string& name, const T& v, double, double, const char* doc) {
    out << name << ": " << v << "  # " << doc << "\n";
  }
  void operator()(const std::string& name, const double& v, double, double, const char* doc) {
    out << name << ": " << std::setprecision(17) << v << "  # " << doc << "\n";
  }
  void operator()(const std::string& name, const std::string& v, double, double, const char* doc) {
    out << name << ": " << v << "  # " << doc << "\n";
  }
};
}  // namespace

bool TrackerRos::saveConfig(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  vision::TrackerConfig c;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    c = config_;
  }
  nh_priv_.param("save_config_to", save_config_to_, save_config_to_);  // read at each call: it may be set later
  if (save_config_to_.empty()) {
    res.success = false;
    res.message = "no file to save to: set " + nh_priv_.resolveName("save_config_to");
    return true;
  }
  YamlLines lines;
  lines.out << "# target_tracker parameters as they were in effect (dynamic_reconfigure included), saved by\n"
            << "# " << nh_priv_.resolveName("save_config") << "; load with tracker.launch config:=<this file> or\n"
            << "# ./yamabico track --config <this file>. Meanings: config/tracker.yaml.\n";
  c.visit(lines);
  try {
    writeFileAtomically(save_config_to_, lines.out.str());
    vision::TrackerConfig check;  // what was written reads back as what is in effect
    loadYamlParams(save_config_to_, check);
    check.check();
  } catch (const std::exception& e) {
    res.success = false;
    res.message = std::string("could not save: ") + e.what();
    return true;
  }
  res.success = true;
  res.message = "saved to " + save_config_to_;
  ROS_INFO("%s: %s", nh_priv_.getNamespace().c_str(), res.message.c_str());
  return true;
}

void TrackerRos::imageCallback(const sensor_msgs::ImageConstPtr& msg) {
  rate_status_->tick();
  // bgr8 / rgb8 as they are (a read-only view, no copy); yuv422, yuyv, bgra8, rgba8 converted; mono,
  // Bayer and the rest dropped with the reason (vision/image_input.h).
  vision::TrackerImage input;
  try {
    input = vision::toTrackerImage(msg->data.data(), msg->data.size(), static_cast<int>(msg->width),
                                   static_cast<int>(msg->height), msg->step, msg->encoding, converted_);
  } catch (const std::invalid_argument& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: %s; image dropped", nh_priv_.getNamespace().c_str(), e.what());
    std::lock_guard<std::mutex> lock(mutex_);
    ++frames_dropped_;
    last_drop_reason_ = e.what();
    return;
  }
  if (input.converted) {
    ROS_INFO_ONCE("%s: converting %s images to bgr8", nh_priv_.getNamespace().c_str(), msg->encoding.c_str());
  }
  const cv::Mat& image = input.image;
  const vision::Encoding encoding = input.encoding;

  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime t0 = ros::WallTime::now();
  const vision::Detection d = tracker_.detect(image, encoding);
  const int state = state_.update(d.visible, d.cx_norm, d.size_measure);
  const double dt = (ros::WallTime::now() - t0).toSec();

  TargetObservation obs = toObservationMsg(d, state, msg->header);
  obs.processing_time = static_cast<float>(dt);
  observation_pub_.publish(obs);

  ++frames_;
  ++window_frames_;
  last_image_wall_ = ros::WallTime::now();
  if (!d.visible) {
    ++frames_unseen_;
    ++window_unseen_;
  }
  if (d.pieces > 1) ++window_pieces_;
  window_time_sum_ += dt;
  window_time_max_ = std::max(window_time_max_, dt);

  if (debug_pub_.getNumSubscribers() > 0) {
    vision::drawDebugImage(image, encoding, d, state, tracker_, debug_image_);
    debug_pub_.publish(cv_bridge::CvImage(msg->header, "bgr8", debug_image_).toImageMsg());
  }
}

void TrackerRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double mean_ms = window_frames_ ? 1e3 * window_time_sum_ / window_frames_ : 0.0;
  const double unseen = window_frames_ ? static_cast<double>(window_unseen_) / window_frames_ : 0.0;
  if (frames_dropped_ > 0 && frames_ == 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "every image dropped: " + last_drop_reason_);
  } else if (window_frames_ == 0) {
    // The camera stopped (or never started): q_policy stops the robot when its states stop coming.
    std::ostringstream os;
    os << "no image on " << nh_.resolveName(names::kCameraImage);
    if (!last_image_wall_.isZero()) os << " for " << std::fixed << std::setprecision(1)
                                       << (ros::WallTime::now() - last_image_wall_).toSec() << " s";
    else os << " yet";
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, os.str());
  } else if (window_unseen_ == window_frames_) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "target not in view");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
  }
  stat.add("frames since last report", window_frames_);
  stat.add("mean processing time [ms]", mean_ms);
  stat.add("max processing time [ms]", 1e3 * window_time_max_);
  stat.add("frames without target since last report", window_unseen_);
  stat.add("share of frames without target", unseen);
  stat.add("frames with the target in pieces since last report (highlight, occluder)", window_pieces_);
  stat.add("frames total", frames_);
  stat.add("frames without target total", frames_unseen_);
  stat.add("frames dropped total (encoding / malformed)", frames_dropped_);
  stat.add("last dropped image", last_drop_reason_.empty() ? std::string("none") : last_drop_reason_);
  stat.add("seconds since the last image",
           last_image_wall_.isZero() ? -1.0 : (ros::WallTime::now() - last_image_wall_).toSec());
  stat.add("lost side memory", vision::lostSideName(state_.lostSide()));
  window_frames_ = window_unseen_ = window_pieces_ = 0;
  window_time_sum_ = window_time_max_ = 0.0;
}

// ---------------------------------------------------------------------------------------------------------
// Nodelet: the same wrapper inside a nodelet manager (zero-copy images from a camera nodelet).

class TargetTrackerNodelet : public WrapperNodelet<TrackerRos> {};

}  // namespace yamabico_rl

PLUGINLIB_EXPORT_CLASS(yamabico_rl::TargetTrackerNodelet, nodelet::Nodelet)
