#include "yamabico_rl/vision/highlight_edge.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace yamabico_rl {
namespace vision {

namespace {

inline int valueAt(const uint8_t* p) { return std::max(p[0], std::max(p[1], p[2])); }

/** The target's rows seen from one border: the right one as it is, the left one mirrored. */
class Side {
 public:
  Side(const cv::Mat& image, const TargetRows& rows, bool right) : image_(image), rows_(rows), right_(right) {}

  bool has(int y) const { return rows_.count[y] > 0; }
  /** [px] columns between the row's outermost pixel of the colour and the border */
  int gap(int y) const { return right_ ? image_.cols - 1 - rows_.x1[y] : rows_.x0[y]; }
  bool reaches(int y, int slack) const { return has(y) && gap(y) <= slack; }
  /** Pixel `i` columns outwards from the row's outermost pixel of the colour (negative: inwards). */
  const uint8_t* pixel(int y, int i) const {
    const int x = right_ ? rows_.x1[y] + i : rows_.x0[y] - i;
    return image_.ptr<uint8_t>(y) + 3 * std::clamp(x, 0, image_.cols - 1);
  }
  void carry(int y) {
    if (right_) rows_.x1[y] = image_.cols - 1;
    else rows_.x0[y] = 0;
  }

 private:
  const cv::Mat& image_;
  TargetRows rows_;
  bool right_;
};

/** Whether the pixels between row y's colour and the border are (mostly) as bright as its edge. */
bool brightToBorder(const Side& s, int y, const HighlightEdgeLimits& lim) {
  const int g = s.gap(y);
  if (g <= 0) return true;
  int edge = 0;
  for (int i = -2; i <= 0; ++i) edge += valueAt(s.pixel(y, i));
  const double min_v = lim.min_bright * edge / 3.0;
  int bright = 0;
  for (int i = 1; i <= g; ++i) bright += valueAt(s.pixel(y, i)) >= min_v;
  return bright >= lim.min_bright_share * g;
}

int carrySide(const cv::Mat& image, const TargetRows& r, bool right, const HighlightEdgeLimits& lim,
              std::vector<uint8_t>& solid) {
  Side s(image, r, right);
  // Rows "solidly" reaching the border: runs of at least min_closing_rows rows whose colour reaches it
  // (rows without the colour, a band across the target, are passed over). A lone row reaching it is a
  // noise pixel of the colour in the stripe, not the target's colour closing it.
  solid.assign(r.y1 - r.y0 + 1, 0);
  bool any = false;
  for (int y = r.y0; y <= r.y1;) {
    if (!s.reaches(y, lim.border_slack)) {
      ++y;
      continue;
    }
    int n = 0, end = y;
    for (int q = y; q <= r.y1 && (!s.has(q) || s.reaches(q, lim.border_slack)); ++q) {
      if (s.has(q)) ++n, end = q;
    }
    if (n >= lim.min_closing_rows) {
      for (int q = y; q <= end; ++q) solid[q - r.y0] = 1;
      any = true;
    }
    y = end + 1;
  }
  if (!any) return 0;  // the target's colour does not reach this border: a wall beside it, not a stripe
  const double max_gap = lim.max_gap * (r.y1 - r.y0 + 1);
  int moved = 0;
  for (int y = r.y0; y <= r.y1;) {
    if (!s.has(y) || solid[y - r.y0]) {
      ++y;
      continue;
    }
    // A stretch [a, b] of rows with the colour short of the border, between solid rows or the blob's ends.
    const int a = y;
    int b = y;
    bool ok = true;
    for (; y <= r.y1 && !solid[y - r.y0]; ++y) {
      if (!s.has(y)) continue;
      b = y;
      ok = ok && s.gap(y) <= max_gap && brightToBorder(s, y, lim);
    }
    // Closed above and below by rows of the colour solidly reaching the border: the target is cut by
    // the border there, and what lies between its colour and the border on these rows is its surface.
    // A stretch open at the blob's top or bottom (even at the image's edge) is not carried: those are
    // the rows of the rim's arc or of a slanting side, with the wall or the floor beside them.
    if (!ok || a == r.y0 || b == r.y1) continue;
    for (int q = a; q <= b; ++q) {
      if (!s.has(q) || s.gap(q) == 0) continue;
      s.carry(q);
      ++moved;
    }
  }
  return moved;
}

}  // namespace

int carryAcrossBorderHighlight(const cv::Mat& image, TargetRows rows, const HighlightEdgeLimits& limits) {
  if (image.empty() || image.type() != CV_8UC3 || rows.y1 < rows.y0 || !rows.count) return 0;
  rows.y0 = std::max(rows.y0, 0);
  rows.y1 = std::min(rows.y1, image.rows - 1);
  std::vector<uint8_t> solid;
  return carrySide(image, rows, true, limits, solid) + carrySide(image, rows, false, limits, solid);
}

}  // namespace vision
}  // namespace yamabico_rl
