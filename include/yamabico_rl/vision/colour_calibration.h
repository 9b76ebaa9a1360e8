#pragma once
/**
 * @file colour_calibration.h
 * @brief Proposes the tracker's HSV box (hue/sat/val bounds of TrackerConfig) from a few images of the
 * user's own target, each with a rectangle (ROI) on the target. ROS-free (OpenCV only).
 *
 * On the robot the target's colour depends on its paint and on the light; the shipped box (hue 20..35,
 * saturation >= 100, value >= 70) fits the simulator's target and ordinary yellow paint. The method:
 *  1. In each ROI, the pixels saturated enough to have a hue (saturation >= min_saturation, value >=
 *     30) vote in a hue histogram; the target's colour is the peak, and its pixels are those within
 *     20 hue units (40 degrees) of it. A highlight, a grey corner of the ROI or a shadow does not vote.
 *  2. The box: the target pixels' hue from the low_percentile-th to the (1 - low_percentile)-th
 *     percentile, widened by hue_margin either side; sat_min and val_min a share (sat_margin,
 *     val_margin) of their low_percentile-th percentiles, so that the same paint in a little less
 *     light or a little paler is still in; sat_max = val_max = 255.
 *  3. The background check: among the pixels away from every ROI (outside the ROI grown by half its
 *     size each side), the share inside the box. When it exceeds max_outside, tighter boxes are tried
 *     (higher sat_min and val_min percentiles, smaller hue margin), and the first that takes at most
 *     max_outside of the background while keeping min_coverage of the target pixels is chosen. If
 *     none does, the widest stays (unless a tighter one keeping the target halves the background
 *     share), with a warning: what no box removes is another object of the target's colour.
 * Each image's figures (target pixels, share of them inside the box, background share inside it) come
 * back with the box, and mask() gives what the box selects in an image, to look at.
 */
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "yamabico_rl/vision/tracker_config.h"

namespace yamabico_rl {
namespace vision {

/** @brief Tuning of the proposal (the defaults suit a painted target under indoor light). */
struct CalibrationOptions {
  int min_saturation = 60;       //!< [0..255] ROI pixels less saturated than this do not vote (highlights, grey)
  double low_percentile = 0.02;  //!< [-] share of the target pixels left out at either end of each range
  int hue_margin = 5;            //!< [hue units] added either side of the target's hue range
  double sat_margin = 0.8;       //!< [-] sat_min = this x the low percentile of the target's saturation
  double val_margin = 0.6;       //!< [-] val_min = this x the low percentile of its value
  double max_outside = 0.005;    //!< [-] background share inside the box above which it is tightened
  double min_coverage = 0.97;    //!< [-] share of the target pixels the box must keep while tightened
};

/** @brief One image (BGR, CV_8UC3) with the rectangle on the target in it. */
struct CalibrationImage {
  std::string name;  //!< for messages (file name)
  cv::Mat bgr;
  cv::Rect roi;      //!< [px] on the target; clipped to the image
};

/** @brief What the proposed box does on one image. */
struct CalibrationImageStats {
  std::string name;
  int target_pixels = 0;   //!< [px] the ROI's pixels of the target's colour (step 1)
  double coverage = 0.0;   //!< [-] share of them inside the box
  double outside = 0.0;    //!< [-] share of the background pixels (away from the ROI) inside the box
};

/** @brief The proposed box and its figures. */
struct CalibrationResult {
  int hue_min = 0, hue_max = 179, sat_min = 0, sat_max = 255, val_min = 0, val_max = 255;
  int hue_peak = 0;                          //!< [hue units] the target's colour
  int target_pixels = 0;                     //!< [px] over all images
  double coverage = 0.0;                     //!< [-] over all images
  double outside = 0.0;                      //!< [-] over all images
  std::vector<CalibrationImageStats> images;
  std::vector<std::string> warnings;         //!< e.g. the box also takes much of the background
};

/**
 * @brief Proposes the box. Throws std::invalid_argument for no image, an image that is not CV_8UC3, an
 * ROI outside its image, ROIs without pixels of any colour (all grey or white), or a target whose hues
 * straddle red (0/180: one box has no wrap-around).
 */
CalibrationResult calibrateColour(const std::vector<CalibrationImage>& images,
                                  const CalibrationOptions& options = CalibrationOptions());

/** @brief The config with the result's six bounds (every other key unchanged), checked. */
TrackerConfig withCalibration(TrackerConfig config, const CalibrationResult& result);

/** @brief CV_8U mask, 255 where the pixel is inside the result's box (cvtColor + inRange). */
cv::Mat calibrationMask(const cv::Mat& bgr, const CalibrationResult& result);

}  // namespace vision
}  // namespace yamabico_rl
