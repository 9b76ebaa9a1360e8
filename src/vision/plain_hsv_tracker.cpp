// PlainHsvTracker: the reference pipeline (cvtColor + inRange + connectedComponentsWithStats), which the
// benchmarks and tests set beside BlobTracker (declared in blob_tracker.h).
#include <opencv2/imgproc.hpp>

#include "yamabico_rl/vision/blob_tracker.h"

namespace yamabico_rl {
namespace vision {

namespace {
/** Largest component (first of equals) among labels 1..n-1, or 0. */
int largestComponent(const cv::Mat& stats, int n) {
  int best = 0, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int a = stats.at<int>(i, cv::CC_STAT_AREA);
    if (a > best_area) {
      best_area = a;
      best = i;
    }
  }
  return best;
}

Detection fromStats(const cv::Mat& stats, const cv::Mat& centroids, int label, int min_area_px, int w, int h) {
  Detection d;
  d.image_width = w;
  d.image_height = h;
  if (label > 0 && stats.at<int>(label, cv::CC_STAT_AREA) >= min_area_px) {
    const int* s = stats.ptr<int>(label);
    d.visible = true;
    d.area = s[cv::CC_STAT_AREA];
    d.bbox = cv::Rect(s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH], s[cv::CC_STAT_HEIGHT]);
    d.cx = centroids.at<double>(label, 0);
    d.cy = centroids.at<double>(label, 1);
  }
  normaliseDetection(d);
  return d;
}
}  // namespace

PlainHsvTracker::PlainHsvTracker(TrackerConfig config) { setConfig(std::move(config)); }

void PlainHsvTracker::setConfig(TrackerConfig config) {
  config.check();
  config_ = std::move(config);
}

Detection PlainHsvTracker::detect(const cv::Mat& image, Encoding encoding) {
  checkTrackerImage(image);
  cv::cvtColor(image, hsv_, encoding == Encoding::Bgr8 ? cv::COLOR_BGR2HSV : cv::COLOR_RGB2HSV);
  cv::inRange(hsv_, cv::Scalar(config_.hue_min, config_.sat_min, config_.val_min),
              cv::Scalar(config_.hue_max, config_.sat_max, config_.val_max), mask_);
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  const int best = largestComponent(stats_, n);
  Detection d =
      fromStats(stats_, centroids_, best, minAreaPixelsFor(config_, image.cols, image.rows), image.cols, image.rows);
  if (d.visible) {
    row_counts_.assign(d.bbox.height, 0);
    for (int y = 0; y < d.bbox.height; ++y) {
      const int* l = labels_.ptr<int>(d.bbox.y + y) + d.bbox.x;
      for (int x = 0; x < d.bbox.width; ++x) row_counts_[y] += l[x] == best;
    }
    d.size_height = sizeHeight(row_counts_.data(), d.bbox.height, config_.size_min_row_pixels);
    normaliseDetection(d);
  }
  return d;
}

}  // namespace vision
}  // namespace yamabico_rl
