#pragma once
/**
 * @file highlight_edge.h
 * @brief A target cut by the image's left or right border with the lamp's highlight stripe between its
 * colour and the border: the rows carried out to the border across the stripe. ROS-free (OpenCV only).
 *
 * A glossy highlight is bright and unsaturated, so the colour box does not see it; inside the target the
 * rows are filled across it (blob_tracker.h), but when the stripe lies between the target's colour and
 * the image border, the target's rows seem to end at the stripe and the centre moves inwards. The same
 * pixels, pale and bright, are what a white or cream wall beside a target that ends there looks like: a
 * per-pixel test cannot tell them apart (tried: it made the tuning split worse, docs/TRACKER.md). The
 * shape can: a stripe on the target's surface lies on rows where the target goes on to the border, so
 * the target's colour itself reaches the border on rows next to it (above or below it, where the stripe
 * fades out or covers only a part of the height), and a wall beside a target that ends before the border
 * never has the target's colour at the border. So the rows of a stretch are carried to the border only
 *  - when it lies between (above and below it) runs of at least min_closing_rows rows whose colour
 *    reaches the border (a lone such row is a noise pixel of the colour inside the stripe, and is
 *    passed over); a stretch open at the target's top or bottom, even at the image's edge, is not
 *    carried: those are the rows of the rim's arc or of a slanting side, with the wall beside them,
 *  - when on each of its rows the gap between colour and border is narrow for the target's height in
 *    view (max_gap: the stripe is a part of a cylinder 0.8 times as wide as it is high), and
 *  - when on each of its rows the pixels between colour and border are (min_bright_share) at least
 *    min_bright as bright as the colour's outermost pixels (a highlight, not the floor or an occluder).
 * Only Detection's centre (rows filled to the border) changes; area, box and size stay the pixels'.
 */
#include <opencv2/core.hpp>

#include "yamabico_rl/vision/colour_threshold.h"

namespace yamabico_rl {
namespace vision {

/** @brief The target's rows as the tracker keeps them, indexed by image row. */
struct TargetRows {
  int y0 = 0, y1 = -1;         //!< [px] first and last row (inclusive)
  const int* count = nullptr;  //!< [px] pixels of the colour on row y (0: none on that row)
  int* x0 = nullptr;           //!< [px] leftmost pixel on row y (valid where count[y] > 0)
  int* x1 = nullptr;           //!< [px] rightmost pixel on row y (valid where count[y] > 0)
};

/** @brief Limits of carryAcrossBorderHighlight (defaults: what the tracker uses). */
struct HighlightEdgeLimits {
  double max_gap = 0.3;       //!< [-] widest stripe between colour and border, by the target's height in view
  double min_bright = 0.8;    //!< [-] a stripe pixel's value (max of B, G, R) at least this of the colour's edge
  double min_bright_share = 0.8;  //!< [-] share of a row's stripe pixels that must be that bright
  int min_closing_rows = 2;   //!< [px] rows reaching the border that close the stripe above and below
  int border_slack = 1;       //!< [px] a row "reaches" the border when its pixel is this close to it
};

/**
 * @brief Moves x1 (right border) or x0 (left border) of the rows of a stretch that passes the tests in
 * the file comment to the border; rows with no pixel of the colour are left alone.
 * @param image the tracked CV_8UC3 image (encoding only matters for the colour, not for the value)
 * @return the number of rows moved (0: nothing taken for a highlight at the border)
 */
int carryAcrossBorderHighlight(const cv::Mat& image, TargetRows rows,
                               const HighlightEdgeLimits& limits = HighlightEdgeLimits());

}  // namespace vision
}  // namespace yamabico_rl
