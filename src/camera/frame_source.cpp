#include "yamabico_rl/camera/frame_source.h"

#include <opencv2/imgcodecs.hpp>

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

namespace yamabico_rl {
namespace camera {

namespace {

bool isDirectory(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* sourceKindName(SourceKind k) {
  switch (k) {
    case SourceKind::Device: return "device";
    case SourceKind::VideoFile: return "video file";
    case SourceKind::Folder: return "folder";
    case SourceKind::Image: return "image";
  }
  return "?";
}

bool isImageFile(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  if (dot == std::string::npos) return false;
  const std::string ext = lower(base.substr(dot + 1));
  for (const char* e : {"png", "jpg", "jpeg", "bmp", "ppm", "pgm", "tif", "tiff"}) {
    if (ext == e) return true;
  }
  return false;
}

SourceKind classifySource(const std::string& s) {
  if (allDigits(s) || s.rfind("/dev/video", 0) == 0) return SourceKind::Device;
  if (isDirectory(s)) return SourceKind::Folder;
  if (isImageFile(s)) return SourceKind::Image;
  return SourceKind::VideoFile;
}

FrameSource::FrameSource(FrameSourceOptions options) : options_(std::move(options)) {
  const std::string& s = options_.source;
  if (s.empty()) throw std::runtime_error("camera: no source given (a device, a video file, a folder or an image)");
  kind_ = classifySource(s);
  switch (kind_) {
    case SourceKind::Folder: {
      DIR* dir = opendir(s.c_str());
      if (!dir) throw std::runtime_error("camera: cannot read the folder '" + s + "'");
      while (const dirent* e = readdir(dir)) {
        const std::string name = e->d_name;
        if (name[0] != '.' && isImageFile(name)) files_.push_back(s + (s.back() == '/' ? "" : "/") + name);
      }
      closedir(dir);
      std::sort(files_.begin(), files_.end());
      if (files_.empty()) {
        throw std::runtime_error("camera: the folder '" + s +
                                 "' holds no image file (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff)");
      }
      break;
    }
    case SourceKind::Image:
      if (!exists(s)) throw std::runtime_error("camera: no such image '" + s + "'");
      still_ = cv::imread(s, cv::IMREAD_UNCHANGED);
      if (still_.empty()) throw std::runtime_error("camera: cannot read the image '" + s + "'");
      if (still_.depth() != CV_8U) throw std::runtime_error("camera: '" + s + "' is not an 8-bit image");
      break;
    case SourceKind::VideoFile:
      if (!exists(s)) {
        throw std::runtime_error("camera: no such file or folder '" + s +
                                 "' (a source is /dev/videoN, a device number, a video file, a folder of images or "
                                 "an image)");
      }
      if (!openCapture()) throw std::runtime_error("camera: cannot open the video file '" + s + "': " + last_error_);
      break;
    case SourceKind::Device:
      if (!openCapture()) throw std::runtime_error("camera: cannot open the video device '" + s + "': " + last_error_);
      break;
  }
}

bool FrameSource::openCapture() {
  capture_.release();
  bool ok = false;
  if (kind_ == SourceKind::Device) {
    if (!allDigits(options_.source) && !exists(options_.source)) {
      last_error_ = "no such device (is the camera plugged in? ls /dev/video*)";
      return false;
    }
    ok = allDigits(options_.source) ? capture_.open(std::stoi(options_.source), cv::CAP_V4L2)
                                    : capture_.open(options_.source, cv::CAP_V4L2);
    if (ok) {
      if (!options_.fourcc.empty()) {
        const std::string f = options_.fourcc + "    ";
        capture_.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]));
      }
      if (options_.width > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, options_.width);
      if (options_.height > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, options_.height);
      if (options_.fps > 0) capture_.set(cv::CAP_PROP_FPS, options_.fps);
      capture_.set(cv::CAP_PROP_BUFFERSIZE, 1);  // the latest frame, not one queued seconds ago
    } else {
      last_error_ = "V4L2 could not open it (in use by another program? no permission?)";
    }
  } else {
    ok = capture_.open(options_.source);
    if (!ok) last_error_ = "no OpenCV video backend reads it (MJPEG AVI always works; others need FFmpeg)";
  }
  return ok;
}

bool FrameSource::reopen() {
  if (kind_ != SourceKind::Device && kind_ != SourceKind::VideoFile) return true;
  return openCapture();
}

FrameSource::Read FrameSource::read(cv::Mat& frame) {
  auto got = [&](const cv::Mat& f) {
    width_ = f.cols;
    height_ = f.rows;
    ++frames_;
    return Read::Frame;
  };
  auto failed = [&](const std::string& why) {
    ++failures_;
    last_error_ = why;
    return Read::Failed;
  };
  switch (kind_) {
    case SourceKind::Image:
      if (still_sent_ && !options_.loop) return Read::End;
      still_sent_ = true;
      frame = still_;
      return got(frame);
    case SourceKind::Folder: {
      if (next_ >= files_.size()) {
        if (!options_.loop) return Read::End;
        next_ = 0;
      }
      const std::string& f = files_[next_++];
      frame = cv::imread(f, cv::IMREAD_UNCHANGED);
      if (frame.empty() || frame.depth() != CV_8U) return failed("cannot read '" + f + "' as an 8-bit image");
      return got(frame);
    }
    case SourceKind::VideoFile:
      if (!capture_.isOpened()) return failed("the video file is not open");
      if (capture_.read(frame) && !frame.empty()) return got(frame);
      if (!options_.loop) return Read::End;
      // At the end: from the start again (reopen where seeking is not supported).
      if (!capture_.set(cv::CAP_PROP_POS_FRAMES, 0) || !capture_.read(frame) || frame.empty()) {
        if (!openCapture() || !capture_.read(frame) || frame.empty()) return failed("cannot read the video from its start");
      }
      return got(frame);
    case SourceKind::Device:
      if (!capture_.isOpened()) return failed("the device is not open");
      if (!capture_.read(frame) || frame.empty()) return failed("no frame from the device (unplugged or stalled?)");
      return got(frame);
  }
  return Read::Failed;
}

std::string FrameSource::describe() const {
  std::ostringstream os;
  os << sourceKindName(kind_) << " " << options_.source;
  if (kind_ == SourceKind::Folder) os << " (" << files_.size() << " images" << (options_.loop ? ", looping" : "") << ")";
  if (kind_ == SourceKind::VideoFile && options_.loop) os << " (looping)";
  if (width_ > 0) os << ", " << width_ << "x" << height_;
  return os.str();
}

}  // namespace camera
}  // namespace yamabico_rl
