#include "yamabico_rl/vision/luma_edge.h"

#include <algorithm>
#include <cmath>

namespace yamabico_rl {
namespace vision {

namespace {

// An edge row with fewer pixels of the colour than this share of the target's fullest row does not decide.
constexpr double kMinEdgeRowShare = 0.25;

inline int luma1000(const uint8_t* p, int ib, int ir) { return 114 * p[ib] + 587 * p[1] + 299 * p[ir]; }

/** Mean luma (ITU-R BT.601, as JPEG's Y) of row y over columns [xa, xb]. */
double rowLuma(const cv::Mat& image, Encoding e, int y, int xa, int xb) {
  const uint8_t* p = image.ptr<uint8_t>(y) + 3 * xa;
  const int ib = e == Encoding::Bgr8 ? 0 : 2, ir = 2 - ib;
  int64_t sum = 0;
  for (int x = xa; x <= xb; ++x, p += 3) sum += luma1000(p, ib, ir);
  return static_cast<double>(sum) / (1000.0 * (xb - xa + 1));
}

/** Mean luma of the target's colour on rows y and y + dir over columns [xa, xb]; negative when fewer
 *  than half of those pixels have the colour (a band across the target, a highlight: no reference). */
double colourLuma(const cv::Mat& image, Encoding e, const HsvThreshold& colour, int y, int dir, int xa, int xb) {
  const int ib = e == Encoding::Bgr8 ? 0 : 2, ir = 2 - ib;
  int64_t sum = 0;
  int n = 0;
  for (int r = y; r != y + 2 * dir; r += dir) {
    if (r < 0 || r >= image.rows) return -1.0;
    const uint8_t* p = image.ptr<uint8_t>(r) + 3 * xa;
    for (int x = xa; x <= xb; ++x, p += 3) {
      if (!colour.containsPixel(p, e)) continue;
      sum += luma1000(p, ib, ir);
      ++n;
    }
  }
  return n < xb - xa + 1 ? -1.0 : static_cast<double>(sum) / (1000.0 * n);
}

/** The edge row `edge` moved inwards (dir +1: the top, -1: the bottom) past rows whose luma is nearer
 *  the background's than the target's, over columns [xa, xb]; -1 when the target's own luma cannot be
 *  read there (a highlight or a band in those columns). */
int lumaEdge(const cv::Mat& image, Encoding e, const HsvThreshold& colour, const TargetRows& rows, int full,
             int edge, int dir, int xa, int xb, const LumaEdgeLimits& lim) {
  const int out_row = edge - 2 * dir;
  if (out_row < 0 || out_row >= image.rows) return edge;  // the target reaches the image's edge
  const double out = rowLuma(image, e, out_row, xa, xb);
  const double in = colourLuma(image, e, colour, edge + (lim.max_trim + 2) * dir, dir, xa, xb);
  if (in < 0.0) return -1;
  const double step = in - out;
  if (std::fabs(step) < lim.min_step) return edge;
  int keep_from = edge;  // the rows from here inwards stay
  for (int i = 0; i <= lim.max_trim; ++i) {
    const int y = edge + i * dir;
    // A row with few pixels of the colour (stray noise pixels touching the target, the tip of its rim's
    // arc) does not decide: it goes only with a row of the background's luma inside it (JPEG's colour
    // bleeds along the whole edge, as wide as the target).
    if (rows.count[y] < kMinEdgeRowShare * full) continue;
    // The row's own pixels within those columns (an arc's top row is narrower than the columns), or
    // all of them when few are.
    int a = std::max(xa, rows.x0[y]), b = std::min(xb, rows.x1[y]);
    if (b - a + 1 < lim.min_row_pixels) a = rows.x0[y], b = rows.x1[y];
    // Few pixels (noise does not average out): the row goes only when it is the background's almost exactly.
    const double share = b - a + 1 < lim.min_row_pixels ? lim.min_share_few : lim.min_share;
    if ((rowLuma(image, e, y, a, b) - out) / step >= share) return keep_from;
    keep_from = y + dir;
  }
  return edge;
}

}  // namespace

RowRange lumaSizeRows(const cv::Mat& image, Encoding e, const HsvThreshold& colour, const TargetRows& rows,
                      RowRange r, const LumaEdgeLimits& lim) {
  if (r.bottom - r.top + 1 < lim.min_height || r.top < rows.y0 || r.bottom > rows.y1) return r;
  // The middle of the target's columns on its fullest row (not a row beside a band across it).
  int m = r.top;
  for (int y = r.top; y <= r.bottom; ++y) {
    if (rows.count[y] > rows.count[m]) m = y;
  }
  // Columns: a quarter of its width, centred where the edge row is (the rim's extreme: the middle of a
  // whole target, the border's side of a target cut by it); else (a highlight there) beside that.
  const int w = rows.x1[m] - rows.x0[m] + 1, q = std::max(lim.min_columns, w / 4);
  RowRange out = r;
  for (int k = 0; k < 2; ++k) {
    const int edge = k == 0 ? r.top : r.bottom, dir = k == 0 ? +1 : -1;
    if (rows.count[edge] == 0) continue;
    const int centre = (rows.x0[edge] + rows.x1[edge] + 1) / 2 - q / 2;
    const int lo = rows.x0[m], hi = rows.x1[m] - q + 1;
    if (hi < lo) break;
    for (int xa : {centre, centre - q, centre + q}) {
      if (xa < lo - q / 2 || xa > hi + q / 2) continue;
      xa = std::clamp(xa, lo, hi);
      const int y = lumaEdge(image, e, colour, rows, rows.count[m], edge, dir, xa, xa + q - 1, lim);
      if (y < 0) continue;
      (k == 0 ? out.top : out.bottom) = y;
      break;
    }
  }
  return out;
}

}  // namespace vision
}  // namespace yamabico_rl
