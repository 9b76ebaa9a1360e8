#include "yamabico_rl/vision/debug_draw.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

namespace yamabico_rl {
namespace vision {

void drawDebugImage(const cv::Mat& image, Encoding encoding, const Detection& d, int state, const BlobTracker& tracker,
                    cv::Mat& out) {
  checkTrackerImage(image);
  if (encoding == Encoding::Bgr8) image.copyTo(out);
  else cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  const int w = out.cols, h = out.rows;
  const int thick = std::max(1, w / 320);
  const double font = std::max(0.35, w / 640.0);

  // Position thresholds.
  const VisionStateConfig& sc = tracker.config().state;
  const cv::Scalar grey(128, 128, 128);
  for (double xn : {sc.position_left_max, sc.position_right_min}) {
    const int x = static_cast<int>(xn * w);
    cv::line(out, cv::Point(x, 0), cv::Point(x, h - 1), grey, 1);
  }

  if (d.visible) {
    // Tint the pixels of the target's colour inside the box magenta, then the box and the centroid.
    const cv::Rect box = d.bbox & cv::Rect(0, 0, w, h);
    const HsvThreshold& thr = tracker.threshold();
    for (int y = box.y; y < box.y + box.height; ++y) {
      const uint8_t* src = image.ptr<uint8_t>(y);
      cv::Vec3b* dst = out.ptr<cv::Vec3b>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (thr.containsPixel(src + 3 * x, encoding)) dst[x] = cv::Vec3b(255, 0, 255);
      }
    }
    cv::rectangle(out, box, cv::Scalar(0, 255, 0), thick);
    const cv::Point c(static_cast<int>(d.cx + 0.5), static_cast<int>(d.cy + 0.5));
    const int arm = std::max(3, w / 40);
    cv::line(out, c - cv::Point(arm, 0), c + cv::Point(arm, 0), cv::Scalar(0, 0, 255), thick);
    cv::line(out, c - cv::Point(0, arm), c + cv::Point(0, arm), cv::Scalar(0, 0, 255), thick);
  }

  char text[64];
  if (d.pieces > 1) std::snprintf(text, sizeof(text), "%d %s (%d pieces)", state, stateShortName(state), d.pieces);
  else std::snprintf(text, sizeof(text), "%d %s", state, stateShortName(state));
  int base = 0;
  const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, thick, &base);
  cv::rectangle(out, cv::Rect(0, 0, ts.width + 6, ts.height + base + 6), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(out, text, cv::Point(3, ts.height + 3), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), thick);
}

}  // namespace vision
}  // namespace yamabico_rl
