#pragma once
/**
 * @file colour_threshold.h
 * @brief Image encodings the tracker accepts, and an HSV box test computed straight from B, G, R.
 *
 * HsvThreshold answers, for one pixel, exactly what `cv::cvtColor(COLOR_BGR2HSV)` followed by
 * `cv::inRange(lower, upper)` answers, without converting the image. It reproduces OpenCV's 8-bit
 * fixed-point formulas (V = max, S = round(255 (V - min) / V), H = round(30 n / (V - min)) with a
 * sector offset n, in 12-bit fixed point) and folds the bounds into small tables at construction:
 *  - for each V, the interval of (V - min) whose saturation is inside [sat_min, sat_max]
 *    (saturation grows with V - min for a fixed V), empty when V is outside [val_min, val_max];
 *  - for each (V - min), at most two intervals of the hue numerator n (one for hues that wrap below 0)
 *    whose hue is inside [hue_min, hue_max] (hue grows with n for a fixed V - min).
 * A test is then a max, a min, a subtraction and four comparisons. Whole rows are scanned 16
 * pixels at a time with SIMD (OpenCV universal intrinsics) against a necessary condition (value in
 * range, 255 (V - min) >= (sat_min - 1) V, and for hue boxes inside (0, 60) blue strictly the
 * smallest channel); only pixels passing it get the exact test, and a run of one colour is tested
 * once. test_blob_tracker checks rowRuns() and contains() against cvtColor + inRange on all 2^24
 * colours.
 */
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "yamabico_rl/vision/tracker_config.h"

namespace yamabico_rl {
namespace vision {

/** @brief Channel order of a CV_8UC3 image (the sensor_msgs/Image encodings "bgr8" and "rgb8"). */
enum class Encoding { Bgr8, Rgb8 };

/** @brief "bgr8" -> Bgr8, "rgb8" -> Rgb8; anything else throws std::invalid_argument naming it. */
Encoding parseEncoding(const std::string& name);
/** @brief "bgr8" or "rgb8". */
const char* encodingName(Encoding e);

/** @brief Exact equivalent of cvtColor(BGR2HSV) + inRange for one HSV box. */
class HsvThreshold {
 public:
  /** @brief Bounds as in TrackerConfig (inclusive, OpenCV 8-bit HSV units). */
  HsvThreshold(int hue_min, int hue_max, int sat_min, int sat_max, int val_min, int val_max);
  explicit HsvThreshold(const TrackerConfig& c)
      : HsvThreshold(c.hue_min, c.hue_max, c.sat_min, c.sat_max, c.val_min, c.val_max) {}

  /** @brief True when the colour (b, g, r), each 0..255, is inside the box. */
  inline bool contains(int b, int g, int r) const {
    const int v = b > g ? (b > r ? b : r) : (g > r ? g : r);
    const int mn = b < g ? (b < r ? b : r) : (g < r ? g : r);
    const int diff = v - mn;
    if (diff < diff_lo_[v] || diff > diff_hi_[v]) return false;
    // OpenCV's sector order: red is the maximum first, then green, then blue.
    const int num = v == r ? g - b : (v == g ? b - r + 2 * diff : r - g + 4 * diff);
    const HueRange& h = hue_[diff];
    return (num >= h.lo1 && num <= h.hi1) || (num >= h.lo2 && num <= h.hi2);
  }

  /** @brief Pixel test on a pointer to 3 bytes in the given channel order. */
  inline bool containsPixel(const uint8_t* p, Encoding e) const {
    return e == Encoding::Bgr8 ? contains(p[0], p[1], p[2]) : contains(p[2], p[1], p[0]);
  }

  /** @brief A run [x0, x1) of pixels inside the box on one row. */
  struct Span {
    int x0, x1;
  };
  /** @brief Appends to `out` the runs of pixels inside the box on a row of `width` 3-byte pixels. */
  void rowRuns(const uint8_t* row, int width, Encoding e, std::vector<Span>& out) const;

  /** @brief Full-resolution mask (CV_8U, 255 inside the box) of a CV_8UC3 image (built from rowRuns). */
  void mask(const cv::Mat& image, Encoding e, cv::Mat& out) const;

 private:
  template <Encoding E>
  void rowRunsT(const uint8_t* row, int width, std::vector<Span>& out) const;

  struct HueRange {
    int16_t lo1 = 1, hi1 = 0, lo2 = 1, hi2 = 0;  // empty by default (lo > hi)
  };
  int16_t diff_lo_[256];
  int16_t diff_hi_[256];
  HueRange hue_[256];
  // Necessary condition used by the SIMD prefilter.
  int pre_val_min_ = 0, pre_val_max_ = 255, pre_sat_ = 0;
  bool pre_blue_min_ = false;  // the box lies strictly between red (0) and green (60): blue is the smallest
};

}  // namespace vision
}  // namespace yamabico_rl
