#include "yamabico_rl/vision/image_input.h"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace yamabico_rl {
namespace vision {

namespace {

enum class Kind { Bgr8, Rgb8, Uyvy, Yuyv, Bgra8, Rgba8, Refused };

Kind kindOf(const std::string& e) {
  if (e == "bgr8") return Kind::Bgr8;
  if (e == "rgb8") return Kind::Rgb8;
  if (e == "yuv422" || e == "uyvy") return Kind::Uyvy;
  if (e == "yuv422_yuy2" || e == "yuyv" || e == "yuy2") return Kind::Yuyv;
  if (e == "bgra8") return Kind::Bgra8;
  if (e == "rgba8") return Kind::Rgba8;
  return Kind::Refused;
}

int bytesPerPixel(Kind k) {
  switch (k) {
    case Kind::Bgr8:
    case Kind::Rgb8: return 3;
    case Kind::Uyvy:
    case Kind::Yuyv: return 2;
    case Kind::Bgra8:
    case Kind::Rgba8: return 4;
    case Kind::Refused: break;
  }
  return 0;
}

[[noreturn]] void refuse(const std::string& e) {
  const std::string taken =
      "the tracker takes bgr8 and rgb8 and converts yuv422 (uyvy), yuv422_yuy2 (yuyv), bgra8 and rgba8";
  if (e == "mono8" || e == "mono16") {
    throw std::invalid_argument("image encoding '" + e +
                                "' has no colour, and the tracker finds the target by its colour: use a colour "
                                "camera or the driver's colour mode (" + taken + ")");
  }
  if (e.rfind("bayer_", 0) == 0) {
    throw std::invalid_argument("image encoding '" + e +
                                "' is a raw Bayer mosaic: debayer it first (image_proc, or the driver's colour "
                                "mode; " + taken + ")");
  }
  throw std::invalid_argument("unsupported image encoding '" + e + "': " + taken);
}

}  // namespace

bool isConvertedEncoding(const std::string& encoding) {
  const Kind k = kindOf(encoding);
  return k != Kind::Refused && k != Kind::Bgr8 && k != Kind::Rgb8;
}

TrackerImage toTrackerImage(const uint8_t* data, size_t size, int width, int height, size_t step,
                            const std::string& encoding, cv::Mat& scratch) {
  const Kind k = kindOf(encoding);
  if (k == Kind::Refused) refuse(encoding);
  const size_t row = static_cast<size_t>(width) * bytesPerPixel(k);
  if (width <= 0 || height <= 0 || step < row || size < step * static_cast<size_t>(height) || data == nullptr) {
    throw std::invalid_argument("malformed " + encoding + " image (" + std::to_string(width) + "x" +
                                std::to_string(height) + ", step " + std::to_string(step) + ", " +
                                std::to_string(size) + " data bytes)");
  }
  if ((k == Kind::Uyvy || k == Kind::Yuyv) && width % 2 != 0) {
    throw std::invalid_argument("malformed " + encoding + " image: YUV 4:2:2 needs an even width, got " +
                                std::to_string(width));
  }
  uint8_t* p = const_cast<uint8_t*>(data);  // read-only views: the tracker does not write into them
  TrackerImage out;
  switch (k) {
    case Kind::Bgr8:
    case Kind::Rgb8:
      out.image = cv::Mat(height, width, CV_8UC3, p, step);
      out.encoding = k == Kind::Bgr8 ? Encoding::Bgr8 : Encoding::Rgb8;
      return out;
    case Kind::Uyvy:
      cv::cvtColor(cv::Mat(height, width, CV_8UC2, p, step), scratch, cv::COLOR_YUV2BGR_UYVY);
      break;
    case Kind::Yuyv:
      cv::cvtColor(cv::Mat(height, width, CV_8UC2, p, step), scratch, cv::COLOR_YUV2BGR_YUY2);
      break;
    case Kind::Bgra8:
      cv::cvtColor(cv::Mat(height, width, CV_8UC4, p, step), scratch, cv::COLOR_BGRA2BGR);
      break;
    case Kind::Rgba8:
      cv::cvtColor(cv::Mat(height, width, CV_8UC4, p, step), scratch, cv::COLOR_RGBA2BGR);
      break;
    case Kind::Refused: break;
  }
  out.image = scratch;
  out.encoding = Encoding::Bgr8;
  out.converted = true;
  return out;
}

}  // namespace vision
}  // namespace yamabico_rl
