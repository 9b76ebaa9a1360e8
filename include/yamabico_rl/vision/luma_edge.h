#pragma once
/**
 * @file luma_edge.h
 * @brief The target's top and bottom rows taken where the brightness (luma) steps, not where the colour
 * fades out. ROS-free (OpenCV only).
 *
 * JPEG (and most cameras' video modes) keep the colour at half the resolution (4:2:0 chroma) and only
 * the luma at full resolution. The target's colour then bleeds a pixel or two into the wall above it
 * and the floor below it: those rows pass the colour box, though their brightness is the wall's or the
 * floor's. At 160x120 that is more than the 3 % of the height the size may be off. So the rows at the
 * target's top and bottom are checked against the luma: over the middle half of the target's columns,
 * a row at the edge counts only when its mean luma lies at least halfway from the background's (two
 * rows beyond the edge) to the target's (its pixels of the colour three and four rows inside; when
 * fewer than half of them have it, a band or a highlight is there and nothing is changed). A row with
 * fewer pixels of the colour than a quarter of the target's fullest row (stray noise pixels touching
 * it, the tip of the rim's arc) does not decide: it goes only with a wider row of the background's luma
 * inside it, since JPEG's colour bleeds along the whole edge. The span can only shrink, by at
 * most a few rows, and only where the step between target and background is clear; a row that is all
 * target (as every row of the simulator's flat renderings is) always counts.
 */
#include <opencv2/core.hpp>

#include "yamabico_rl/vision/colour_threshold.h"
#include "yamabico_rl/vision/highlight_edge.h"

namespace yamabico_rl {
namespace vision {

/** @brief Rows [top, bottom] (inclusive) of the target's size span. */
struct RowRange {
  int top = 0, bottom = -1;
};

/** @brief Limits of lumaSizeRows (defaults: what the tracker uses). */
struct LumaEdgeLimits {
  int max_trim = 5;        //!< [px] most rows taken off at the top and at the bottom each
  double min_step = 16.0;  //!< [0..255] smallest luma difference between target and background to act on
  double min_share = 0.35; //!< [-] an edge row counts when its luma lies this far from the background's to the target's
  int min_height = 16;     //!< [px] shorter spans are left as they are
  int min_columns = 2;     //!< [px] fewest columns to read the luma over
  int min_row_pixels = 4;  //!< [px] an edge row with fewer pixels than this ...
  double min_share_few = 0.1;  //!< [-] ... counts from this share on (noise does not average out)
};

/**
 * @brief The span `colour_rows` (from the colour's row counts) with the edge rows whose luma is the
 * background's taken off (see the file comment).
 * @param colour the colour box (the target's own luma is taken from its pixels inside it)
 * @param rows the target's rows (extents per row, to pick the middle half of its columns)
 */
RowRange lumaSizeRows(const cv::Mat& image, Encoding e, const HsvThreshold& colour, const TargetRows& rows,
                      RowRange colour_rows,
                      const LumaEdgeLimits& limits = LumaEdgeLimits());

}  // namespace vision
}  // namespace yamabico_rl
