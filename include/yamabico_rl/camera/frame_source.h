#pragma once
/**
 * @file frame_source.h
 * @brief Camera frames from a V4L device, a video file, a folder of images or one image, through
 * cv::VideoCapture and cv::imread. ROS-free; the `camera` node (ros/camera_ros.h) publishes them.
 *
 * The source string decides the kind:
 *  - "/dev/videoN" or a bare number N: a V4L2 device (the requested size, frame rate and pixel format
 *    are asked for; what the device gives is what it gives, see width() / height()); a read that
 *    fails (unplugged, stalled) returns Failed, and reopen() tries again;
 *  - a directory: its image files (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff) in name order;
 *  - a file with one of those extensions: that image, every read;
 *  - any other file: a video (whatever OpenCV's backends read: MJPEG AVI always, more with FFmpeg).
 * Files, folders and videos start again at their end when `loop` is set; else the read after the
 * last frame returns End (the camera has stopped, as a real one can).
 * Frames are CV_8UC3 BGR, or CV_8UC1 from a grey image or a mono device (passed on as they are, so
 * that the tracker refuses them saying why instead of seeing a grey world).
 */
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>
#include <vector>

namespace yamabico_rl {
namespace camera {

/** @brief What a source string names. */
enum class SourceKind { Device, VideoFile, Folder, Image };
/** @brief "device", "video file", "folder", "image". */
const char* sourceKindName(SourceKind k);
/** @brief The kind a source string names (a path that does not exist is a video file, and fails to open). */
SourceKind classifySource(const std::string& source);
/** @brief Image file extensions a folder's frames are taken from. */
bool isImageFile(const std::string& path);

/** @brief How to open a source. */
struct FrameSourceOptions {
  std::string source;        //!< device, file or folder (see the file comment)
  bool loop = true;          //!< files and folders: start again at the end
  int width = 0;             //!< [px] device: requested width; 0 = the device's default
  int height = 0;            //!< [px] device: requested height; 0 = the device's default
  double fps = 0.0;          //!< [Hz] device: requested frame rate; 0 = the device's default
  std::string fourcc;        //!< device: requested pixel format (e.g. MJPG, YUYV); empty = default
};

class FrameSource {
 public:
  enum class Read { Frame, End, Failed };

  /** @brief Opens the source; throws std::runtime_error saying what could not be opened and why. */
  explicit FrameSource(FrameSourceOptions options);

  /** @brief The next frame into `frame`: Frame, End (no more: loop off), Failed (see lastError()). */
  Read read(cv::Mat& frame);
  /** @brief Devices: closes and opens the device again; true when it opened. Others: true. */
  bool reopen();

  SourceKind kind() const { return kind_; }
  const FrameSourceOptions& options() const { return options_; }
  /** @brief "device /dev/video0 (640x480 at 30 Hz)", "folder frames/ (12 images)", ... */
  std::string describe() const;
  /** @brief [px] size of the last frame read (0 before the first). */
  int width() const { return width_; }
  int height() const { return height_; }
  /** @brief Frames read so far, and reads that failed. */
  long long framesRead() const { return frames_; }
  long long failures() const { return failures_; }
  const std::string& lastError() const { return last_error_; }
  /** @brief Folders: the files, in the order they are read. */
  const std::vector<std::string>& files() const { return files_; }

 private:
  bool openCapture();

  FrameSourceOptions options_;
  SourceKind kind_;
  cv::VideoCapture capture_;
  std::vector<std::string> files_;
  size_t next_ = 0;
  cv::Mat still_;
  bool still_sent_ = false;
  int width_ = 0, height_ = 0;
  long long frames_ = 0, failures_ = 0;
  std::string last_error_;
};

}  // namespace camera
}  // namespace yamabico_rl
