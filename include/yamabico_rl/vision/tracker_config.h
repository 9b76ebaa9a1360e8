#pragma once
/**
 * @file tracker_config.h
 * @brief Every parameter of the yellow-blob tracker and of the vision-state quantiser. The keys are
 * flat and identical in config/tracker.yaml, cfg/Tracker.cfg (dynamic_reconfigure) and the
 * target_tracker node's private parameters; visit() lists each one once with its range.
 */
#include <string>

#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace vision {

/**
 * @brief Colour box, blob filter and state thresholds.
 *
 * The colour box is in OpenCV's 8-bit HSV (cv::COLOR_BGR2HSV: hue 0..179 = degrees / 2, saturation
 * and value 0..255): a pixel is the target's colour exactly when cvtColor + inRange with these bounds
 * would say so (the tracker computes the same test without converting the image).
 */
struct TrackerConfig {
  int hue_min = 20;         //!< [0..179] lowest hue (OpenCV units: degrees / 2); yellow is about 30
  int hue_max = 35;         //!< [0..179] highest hue (no wrap-around: hue_min <= hue_max)
  int sat_min = 100;        //!< [0..255] lowest saturation (rejects white walls and grey floor)
  int sat_max = 255;        //!< [0..255] highest saturation
  int val_min = 70;         //!< [0..255] lowest value (brightness; keeps shaded yellow)
  int val_max = 255;        //!< [0..255] highest value
  double min_area = 0.0005; //!< [-] smallest blob, as a fraction of the image's pixels (0.0005: 10 px at 160x120)
  int subsample = 0;        //!< [px] coarse grid step; 0 = automatic (about width / 160), 1 = full resolution
  /** [px] rows of the blob with fewer pixels than this do not count for its height (the size measure):
   *  a stray pixel of the colour touching the blob (camera noise) must not make it taller. Not applied
   *  (taken as 1) when the blob's widest row has fewer than 4 times this many pixels. */
  int size_min_row_pixels = 2;
  /** [-] pieces of the colour are taken as one target when they lie side by side (sharing rows) or one
   *  above the other (sharing columns) with a gap of at most this fraction of their joint height: a
   *  highlight, an occluder or JPEG blocks split the target, a separate object lies farther away. The
   *  centre is then that of the pieces' silhouette with each row filled from its leftmost to its
   *  rightmost pixel. 0: the largest piece alone and the mean of its pixels (the plain pipeline). */
  double merge_gap = 0.3;
  /** [-] pieces side by side must share at least this fraction of the taller one's rows; pieces one
   *  above the other this fraction of the wider one's columns (so a farther, smaller object beside the
   *  target is not taken for a part of it) */
  double merge_overlap = 0.6;
  VisionStateConfig state;  //!< position and size thresholds, default lost side

  template <class V>
  void visit(V& v) {
    v("hue_min", hue_min, 0, 179, "[0..179] lowest hue (OpenCV 8-bit HSV, degrees / 2)");
    v("hue_max", hue_max, 0, 179, "[0..179] highest hue");
    v("sat_min", sat_min, 0, 255, "[0..255] lowest saturation");
    v("sat_max", sat_max, 0, 255, "[0..255] highest saturation");
    v("val_min", val_min, 0, 255, "[0..255] lowest value");
    v("val_max", val_max, 0, 255, "[0..255] highest value");
    v("min_area", min_area, 0.0, 1.0, "[-] smallest blob as a fraction of the image area");
    v("subsample", subsample, 0, 16, "[px] coarse grid step; 0 = automatic, 1 = full resolution");
    v("size_min_row_pixels", size_min_row_pixels, 1, 64,
      "[px] rows with fewer pixels do not count for the blob's height");
    v("merge_gap", merge_gap, 0.0, 1.0,
      "[-] largest gap between pieces of one target, as a fraction of their joint height; 0 = the largest piece alone");
    v("merge_overlap", merge_overlap, 0.0, 1.0,
      "[-] rows (side by side) or columns (one above the other) pieces of one target must share");
    state.visit(v);
  }

  /** @brief Range checks and the relations between fields (min <= max); throws yamabico_rl::ParamError. */
  void check();
};

}  // namespace vision
}  // namespace yamabico_rl
