#include "yamabico_rl/vision/blob_tracker.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/vision/highlight_edge.h"
#include "yamabico_rl/vision/luma_edge.h"

namespace yamabico_rl {
namespace vision {

void TrackerConfig::check() {
  checkParams(*this);
  auto order = [](const char* lo_name, int lo, const char* hi_name, int hi) {
    if (lo > hi) {
      throw ParamError(std::string("parameter '") + lo_name + "' (" + std::to_string(lo) + ") must not exceed '" +
                       hi_name + "' (" + std::to_string(hi) + ")");
    }
  };
  order("hue_min", hue_min, "hue_max", hue_max);
  order("sat_min", sat_min, "sat_max", sat_max);
  order("val_min", val_min, "val_max", val_max);
  state.check();
}

void normaliseDetection(Detection& d) {
  if (!d.visible || d.image_width <= 0 || d.image_height <= 0) {
    const int w = d.image_width, h = d.image_height;
    d = Detection();
    d.image_width = w;
    d.image_height = h;
    return;
  }
  const double w = d.image_width, h = d.image_height;
  if (d.size_height <= 0) d.size_height = d.bbox.height;
  d.size_measure = d.size_height / h;
  d.cx_norm = (d.cx + 0.5) / w;
  d.cy_norm = (d.cy + 0.5) / h;
  d.area_norm = d.area / (w * h);
  d.bbox_norm = cv::Rect2d(d.bbox.x / w, d.bbox.y / h, d.bbox.width / w, d.bbox.height / h);
}

RowRange sizeRows(const int* counts, int rows, int min_row_pixels) {
  int widest = 0;
  for (int i = 0; i < rows; ++i) widest = std::max(widest, counts[i]);
  const int q = widest < 4 * min_row_pixels ? 1 : min_row_pixels;
  RowRange r{-1, -2};
  for (int i = 0; i < rows; ++i) {
    if (counts[i] >= q) {
      if (r.top < 0) r.top = i;
      r.bottom = i;
    }
  }
  return r;
}

int sizeHeight(const int* counts, int rows, int min_row_pixels) {
  const RowRange r = sizeRows(counts, rows, min_row_pixels);
  return r.top < 0 ? 0 : r.bottom - r.top + 1;
}

void checkTrackerImage(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("the tracker got an empty image");
  if (image.type() != CV_8UC3) {
    throw std::invalid_argument("the tracker takes 8-bit 3-channel images (bgr8 or rgb8), got OpenCV type " +
                                std::to_string(image.type()) + " with " + std::to_string(image.channels()) +
                                " channel(s)");
  }
}

int minAreaPixelsFor(const TrackerConfig& c, int width, int height) {
  return std::max(1, static_cast<int>(std::lround(c.min_area * static_cast<double>(width) * height)));
}

namespace {
inline uint32_t packPixel(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16);
}
}  // namespace

// ---------------------------------------------------------------------------------------------------------
// BlobTracker

void BlobTracker::Accum::addRow(int y, int x0, int x1, int64_t len) {
  if (rows[y] == 0) {
    row_x0[y] = x0;
    row_x1[y] = x1;
  } else {
    row_x0[y] = std::min(row_x0[y], x0);
    row_x1[y] = std::max(row_x1[y], x1);
  }
  rows[y] += static_cast<int>(len);
}

void BlobTracker::Accum::addRun(int y, int x0, int x1) {
  const int64_t len = x1 - x0;
  n += len;
  addRow(y, x0, x1 - 1, len);
  sx += static_cast<int64_t>(x0 + x1 - 1) * len / 2;
  sy += len * y;
  min_x = std::min(min_x, x0);
  max_x = std::max(max_x, x1 - 1);
  min_y = std::min(min_y, y);
  max_y = std::max(max_y, y);
}

void BlobTracker::Accum::addBlock(int x0, int y0, int x1, int y1) {
  const int64_t w = x1 - x0, h = y1 - y0;
  n += w * h;
  for (int y = y0; y < y1; ++y) addRow(y, x0, x1 - 1, w);
  sx += h * (static_cast<int64_t>(x0 + x1 - 1) * w / 2);
  sy += w * (static_cast<int64_t>(y0 + y1 - 1) * h / 2);
  min_x = std::min(min_x, x0);
  max_x = std::max(max_x, x1 - 1);
  min_y = std::min(min_y, y0);
  max_y = std::max(max_y, y1 - 1);
}

void BlobTracker::Accum::add(const Accum& o) {
  if (o.n == 0) return;
  n += o.n;
  sx += o.sx;
  sy += o.sy;
  min_x = std::min(min_x, o.min_x);
  max_x = std::max(max_x, o.max_x);
  min_y = std::min(min_y, o.min_y);
  max_y = std::max(max_y, o.max_y);
  for (int y = o.min_y; y <= o.max_y; ++y) {
    if (o.rows[y] > 0) addRow(y, o.row_x0[y], o.row_x1[y], o.rows[y]);
  }
}

void BlobTracker::Accum::toDetection(Detection& d, int min_row_pixels, bool fill) const {
  d.visible = true;
  d.area = static_cast<int>(n);
  d.cx = static_cast<double>(sx) / static_cast<double>(n);
  d.cy = static_cast<double>(sy) / static_cast<double>(n);
  if (fill) {
    // Integer sums: for a row that is one run this is exactly the pixels' sum, so a blob with one run
    // per row gets the very same centre as without filling.
    int64_t fn = 0, fsx = 0, fsy = 0;
    for (int y = min_y; y <= max_y; ++y) {
      if (rows[y] == 0) continue;
      const int64_t len = row_x1[y] - row_x0[y] + 1;
      fn += len;
      fsx += static_cast<int64_t>(row_x0[y] + row_x1[y]) * len / 2;
      fsy += len * y;
    }
    d.cx = static_cast<double>(fsx) / static_cast<double>(fn);
    d.cy = static_cast<double>(fsy) / static_cast<double>(fn);
  }
  d.bbox = cv::Rect(min_x, min_y, max_x - min_x + 1, max_y - min_y + 1);
  d.size_height = sizeHeight(rows + min_y, d.bbox.height, min_row_pixels);
}

void BlobTracker::reserveRows(int slots, int h) {
  const size_t need = static_cast<size_t>(3) * h * slots;
  if (row_scratch_.size() < need) row_scratch_.resize(need);
}

void BlobTracker::rowsFor(Accum& acc, int slot, int h) {
  const size_t need = static_cast<size_t>(3) * h * (slot + 1);
  if (row_scratch_.size() < need) throw std::logic_error("BlobTracker: row scratch not reserved");
  int* base = row_scratch_.data() + static_cast<size_t>(3) * h * slot;
  std::fill(base, base + h, 0);
  acc.rows = base;
  acc.row_x0 = base + h;
  acc.row_x1 = base + 2 * h;
}

namespace {
// A piece that fills less than this share of its box is a ring or a scatter: the colour fringe around
// an object where two other colours blend, or noise; it is not taken in as a part of the target.
constexpr double kMinPieceFill = 0.3;
bool dense(int64_t n, int w, int h) { return static_cast<double>(n) >= kMinPieceFill * w * h; }
}  // namespace

bool BlobTracker::sideBySide(const Piece& a, const Piece& b, double gap_scale) const {
  const int ah = a.y1 - a.y0 + 1, bh = b.y1 - b.y0 + 1;
  const int shared_rows = std::min(a.y1, b.y1) - std::max(a.y0, b.y0) + 1;
  const int gap_x = std::max(a.x0, b.x0) - std::min(a.x1, b.x1) - 1;
  return shared_rows >= config_.merge_overlap * std::max(ah, bh) && gap_x <= config_.merge_gap * gap_scale;
}

bool BlobTracker::joinable(const Piece& a, const Piece& b) const {
  const int ah = a.y1 - a.y0 + 1, bh = b.y1 - b.y0 + 1, aw = a.x1 - a.x0 + 1, bw = b.x1 - b.x0 + 1;
  if (!dense(a.n, aw, ah) || !dense(b.n, bw, bh)) return false;
  const int joint_h = std::max(a.y1, b.y1) - std::min(a.y0, b.y0) + 1;
  const int joint_w = std::max(a.x1, b.x1) - std::min(a.x0, b.x0) + 1;
  // Side by side: they share most of the taller one's rows; the gap is at most merge_gap of the joint
  // box's height, or of half its width (short pieces: the target's top above a band, split again by
  // a highlight).
  if (sideBySide(a, b, std::max(joint_h, joint_w / 2))) return true;
  // One above the other: they share most of the wider one's columns, the gap is at most merge_gap of
  // the joint height, and neither is a thin line (a JPEG ringing or a colour fringe along the
  // target's edge is one to three rows: at most a tenth of the joint height).
  const int shared_cols = std::min(a.x1, b.x1) - std::max(a.x0, b.x0) + 1;
  const int gap_y = std::max(a.y0, b.y0) - std::min(a.y1, b.y1) - 1;
  return shared_cols >= config_.merge_overlap * std::max(aw, bw) && gap_y <= config_.merge_gap * joint_h &&
         10 * std::min(ah, bh) >= joint_h;
}

int BlobTracker::groupPieces() {
  const int n = static_cast<int>(pieces_.size());
  group_.resize(n);
  for (int i = 0; i < n; ++i) group_[i] = i;
  if (config_.merge_gap <= 0.0 || n < 2) return 0;
  // Two pieces that are joinable are one target, and so are two groups whose boxes are (a target's
  // top and bottom, each split by a highlight, are joined as halves first). Few pieces: at most
  // kMaxPieces, so the quadratic passes cost nothing next to the labelling.
  auto root = [this](int a) {
    while (group_[a] != a) a = group_[a] = group_[group_[a]];
    return a;
  };
  auto unite = [&](int a, int b) {
    a = root(a);
    b = root(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    group_[b] = a;  // the root is the group's largest piece (pieces are sorted by size)
    return true;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (joinable(pieces_[i], pieces_[j])) unite(i, j);
    }
  }
  std::vector<Piece>& box = group_boxes_;
  for (bool changed = true; changed;) {
    changed = false;
    box.assign(n, Piece{INT_MAX, INT_MAX, -1, -1, 0});
    for (int i = 0; i < n; ++i) {
      Piece& b = box[root(i)];
      const Piece& p = pieces_[i];
      b = Piece{std::min(b.x0, p.x0), std::min(b.y0, p.y0), std::max(b.x1, p.x1), std::max(b.y1, p.y1), b.n + p.n};
    }
    for (int i = 0; i < n && !changed; ++i) {
      if (root(i) != i) continue;
      for (int j = i + 1; j < n && !changed; ++j) {
        if (root(j) != j) continue;
        if (joinable(box[i], box[j])) {
          changed = unite(i, j);
          continue;
        }
        // Two groups side by side with a wider gap than their own height allows (a short top split by
        // a broad highlight) are one target when together they lie on top of (or under) a third.
        const int joint_w = std::max(box[i].x1, box[j].x1) - std::min(box[i].x0, box[j].x0) + 1;
        if (!sideBySide(box[i], box[j], joint_w)) continue;
        const Piece both{std::min(box[i].x0, box[j].x0), std::min(box[i].y0, box[j].y0),
                         std::max(box[i].x1, box[j].x1), std::max(box[i].y1, box[j].y1), box[i].n + box[j].n};
        for (int m = 0; m < n && !changed; ++m) {
          if (m != i && m != j && root(m) == m && joinable(both, box[m])) {
            unite(i, j);
            unite(i, m);
            changed = true;
          }
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) group_[i] = root(i);
  // The group with the most pixels; of equals, the one holding the larger piece.
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (group_[i] == i && box[i].n > box[best].n) best = i;
  }
  return best;
}

BlobTracker::BlobTracker(TrackerConfig config) : config_(), threshold_(config_) { setConfig(std::move(config)); }

void BlobTracker::setConfig(TrackerConfig config) {
  config.check();
  threshold_ = HsvThreshold(config);
  config_ = std::move(config);
}

int BlobTracker::subsampleFor(int width, int height) const {
  if (config_.subsample > 0) return config_.subsample;
  return std::max(1, std::min(width / 160, height / 120));
}

int BlobTracker::minAreaPixels(int width, int height) const { return minAreaPixelsFor(config_, width, height); }

Detection BlobTracker::detect(const cv::Mat& image, Encoding encoding) {
  checkTrackerImage(image);
  const int k = subsampleFor(image.cols, image.rows);
  return k <= 1 ? detectFull(image, encoding) : detectCoarse(image, encoding, k);
}

void BlobTracker::scanRow(const cv::Mat& image, Encoding e, int y, std::vector<Run>& out) {
  spans_.clear();
  threshold_.rowRuns(image.ptr<uint8_t>(y), image.cols, e, spans_);
  for (const auto& s : spans_) out.push_back(Run{y, s.x0, s.x1, s.x1 - s.x0});
}

void BlobTracker::labelRuns(const std::vector<Run>& runs) {
  const int n = static_cast<int>(runs.size());
  parent_.resize(n);
  for (int i = 0; i < n; ++i) parent_[i] = i;
  auto find = [this](int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  };
  int prev_begin = 0, prev_end = 0;
  int i = 0;
  while (i < n) {
    const int row = runs[i].row;
    const int begin = i;
    while (i < n && runs[i].row == row) ++i;
    if (prev_end > prev_begin && runs[prev_begin].row == row - 1) {
      int j = prev_begin;
      for (int c = begin; c < i; ++c) {
        // 8-connectivity: [a0, a1) and [b0, b1) on neighbouring rows touch when a0 <= b1 and b0 <= a1.
        while (j < prev_end && runs[j].x1 < runs[c].x0) ++j;
        for (int m = j; m < prev_end && runs[m].x0 <= runs[c].x1; ++m) {
          const int ra = find(c), rb = find(m);
          if (ra < rb) parent_[rb] = ra;
          else if (rb < ra) parent_[ra] = rb;
        }
      }
    }
    prev_begin = begin;
    prev_end = i;
  }
  for (int r = 0; r < n; ++r) parent_[r] = find(r);  // roots are the raster-first run of each component
}

namespace {
// Pieces taken into account for one target (the largest ones); more would only be noise.
constexpr int kMaxPieces = 32;
}  // namespace

Detection BlobTracker::detectFull(const cv::Mat& image, Encoding e) {
  const int w = image.cols, h = image.rows;
  pixel_runs_.clear();
  for (int y = 0; y < h; ++y) scanRow(image, e, y, pixel_runs_);
  labelRuns(pixel_runs_);
  const int n = static_cast<int>(pixel_runs_.size());
  // Area per component (at its root); the largest wins, the raster-first of equals.
  stack_.assign(n, 0);
  for (int i = 0; i < n; ++i) stack_[parent_[i]] += pixel_runs_[i].pixels;
  // Candidates: every component of at least min_area, the largest first (raster order among equals);
  // without merging only the largest.
  const int min_px = minAreaPixels(w, h);
  std::vector<int>& roots = row_start_;
  roots.clear();
  for (int i = 0; i < n; ++i) {
    if (parent_[i] == i && stack_[i] >= min_px) roots.push_back(i);
  }
  std::stable_sort(roots.begin(), roots.end(), [this](int a, int b) { return stack_[a] > stack_[b]; });
  const size_t keep = config_.merge_gap > 0.0 ? static_cast<size_t>(kMaxPieces) : 1;
  if (roots.size() > keep) roots.resize(keep);
  accs_.assign(roots.size(), Accum());
  reserveRows(static_cast<int>(roots.size()) + 1, h);
  piece_of_.assign(n, -1);
  for (size_t j = 0; j < roots.size(); ++j) {
    piece_of_[roots[j]] = static_cast<int>(j);
    rowsFor(accs_[j], static_cast<int>(j) + 1, h);
  }
  if (!roots.empty()) {
    for (int i = *std::min_element(roots.begin(), roots.end()); i < n; ++i) {
      const int p = piece_of_[parent_[i]];
      if (p >= 0) accs_[p].addRun(pixel_runs_[i].row, pixel_runs_[i].x0, pixel_runs_[i].x1);
    }
  }
  return finish(image, e);
}

namespace {
// Borders of a block holding a pixel of the colour (which neighbours an 8-connected blob can reach).
constexpr unsigned kTop = 1, kBottom = 2, kLeft = 4, kRight = 8;
constexpr unsigned kTopLeft = 16, kTopRight = 32, kBottomLeft = 64, kBottomRight = 128;
constexpr unsigned kAllBorders = 255;
}  // namespace

unsigned BlobTracker::addBlockPixels(const cv::Mat& image, Encoding e, int x0, int y0, int x1, int y1,
                                     Accum& acc) const {
  unsigned borders = 0;
  for (int y = y0; y < y1; ++y) {
    const uint8_t* p = image.ptr<uint8_t>(y) + 3 * x0;
    uint32_t last = 0xffffffffu;
    bool last_in = false;
    int open = -1;
    bool first_in = false, last_pixel_in = false;
    bool any = false;
    for (int x = x0; x < x1; ++x, p += 3) {
      const uint32_t c = packPixel(p);
      if (c != last) {
        last = c;
        last_in = threshold_.containsPixel(p, e);
      }
      if (last_in) {
        any = true;
        if (x == x0) first_in = true;
        if (open < 0) open = x;
      } else if (open >= 0) {
        acc.addRun(y, open, x);
        open = -1;
      }
    }
    if (open >= 0) {
      acc.addRun(y, open, x1);
      last_pixel_in = true;
    }
    if (!any) continue;
    if (first_in) borders |= kLeft;
    if (last_pixel_in) borders |= kRight;
    if (y == y0) borders |= kTop | (first_in ? kTopLeft : 0) | (last_pixel_in ? kTopRight : 0);
    if (y == y1 - 1) borders |= kBottom | (first_in ? kBottomLeft : 0) | (last_pixel_in ? kBottomRight : 0);
  }
  return borders;
}

void BlobTracker::growFrom(const cv::Mat& image, Encoding e, int k, int root, uint8_t mark, Accum& acc) {
  const int w = image.cols, h = image.rows;
  const int gw = (w + k - 1) / k, gh = (h + k - 1) / k;
  const int pw = gw + 2;  // row length of the padded any_ / full_ grids
  stack_.clear();
  const int nruns = static_cast<int>(cell_runs_.size());
  for (int i = root; i < nruns; ++i) {
    if (parent_[i] != root) continue;
    const Run& r = cell_runs_[i];
    for (int gx = r.x0; gx < r.x1; ++gx) {
      uint8_t& v = visited_[r.row * gw + gx];
      if (v) {
        // An earlier candidate's growth reached this blob. Without merging it is taken as a part of
        // that one; with merging it may have taken only the blocks it shares with it (pieces within k
        // pixels of each other): grow the rest, the merge joins the two.
        if (v != mark && config_.merge_gap <= 0.0) return;
        continue;
      }
      v = mark;
      stack_.push_back(r.row * gw + gx);
    }
  }
  while (!stack_.empty()) {
    const int cell = stack_.back();
    stack_.pop_back();
    const int gy = cell / gw, gx = cell % gw;
    const int x0 = gx * k, x1 = std::min(w, x0 + k), y0 = gy * k, y1 = std::min(h, y0 + k);
    const int pi = (gy + 1) * pw + gx + 1;
    // A block lying between two row segments that are wholly of the colour is taken as wholly of the
    // colour (exact for convex shapes: the block is inside the hull of the two segments).
    unsigned borders;
    if (full_[pi] && full_[pi - pw] && full_[pi + pw]) {
      acc.addBlock(x0, y0, x1, y1);
      borders = kAllBorders;
    } else {
      borders = addBlockPixels(image, e, x0, y0, x1, y1, acc);
    }
    if (!borders) continue;
    // Grow only across borders with a pixel of the colour on them: sparse noise pixels of the colour
    // around the blob (real images) then do not chain blocks together.
    static const unsigned kFacing[3][3] = {{kTopLeft, kTop, kTopRight}, {kLeft, 0, kRight},
                                           {kBottomLeft, kBottom, kBottomRight}};
    for (int dy = -1; dy <= 1; ++dy) {
      const int ny = gy + dy;
      if (ny < 0 || ny >= gh) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = gx + dx;
        if (nx < 0 || nx >= gw || !(borders & kFacing[dy + 1][dx + 1])) continue;
        uint8_t& v = visited_[ny * gw + nx];
        if (!v) {
          v = mark;
          stack_.push_back(ny * gw + nx);
        }
      }
    }
  }
}

Detection BlobTracker::detectCoarse(const cv::Mat& image, Encoding e, int k) {
  const int w = image.cols, h = image.rows;
  const int gw = (w + k - 1) / k, gh = (h + k - 1) / k;
  const int pw = gw + 2;
  any_.assign(static_cast<size_t>(pw) * (gh + 2), 0);
  full_.assign(static_cast<size_t>(pw) * (gh + 2), 0);
  visited_.assign(static_cast<size_t>(gw) * gh, 0);
  pixel_runs_.clear();
  cell_runs_.clear();
  // One row in k, at full horizontal resolution: a run of the colour marks the blocks it touches
  // (any_) and those whose whole row segment it covers (full_); runs are merged per block row.
  for (int gy = 0; gy < gh; ++gy) {
    const int y = std::min(gy * k + k / 2, h - 1);
    const size_t first = pixel_runs_.size();
    scanRow(image, e, y, pixel_runs_);
    uint8_t* any_row = &any_[(gy + 1) * pw + 1];
    uint8_t* full_row = &full_[(gy + 1) * pw + 1];
    for (size_t i = first; i < pixel_runs_.size(); ++i) {
      const Run& r = pixel_runs_[i];
      const int c0 = r.x0 / k, c1 = (r.x1 - 1) / k;
      for (int c = c0; c <= c1; ++c) {
        any_row[c] = 1;
        if (c * k >= r.x0 && std::min(w, c * k + k) <= r.x1) full_row[c] = 1;
      }
      if (!cell_runs_.empty() && cell_runs_.back().row == gy && cell_runs_.back().x1 >= c0) {
        cell_runs_.back().x1 = std::max(cell_runs_.back().x1, c1 + 1);
        cell_runs_.back().pixels += r.pixels;
      } else {
        cell_runs_.push_back(Run{gy, c0, c1 + 1, r.pixels});
      }
    }
  }
  labelRuns(cell_runs_);
  const int n = static_cast<int>(cell_runs_.size());

  // Candidates: with merging, every component whose sampled pixels stand for at least half of
  // min_area (the largest kMaxPieces); without, the one with the most sampled pixels and up to two
  // others with at least half as many (their full-resolution areas may come out in another order).
  std::vector<int>& score = row_start_;
  score.assign(n, 0);
  for (int i = 0; i < n; ++i) score[parent_[i]] += cell_runs_[i].pixels;
  const int min_px = minAreaPixels(w, h);
  std::vector<int>& cand = stack_;  // growFrom uses stack_ too: copy the candidates out first
  cand.clear();
  for (int i = 0; i < n; ++i) {
    if (parent_[i] == i && score[i] > 0) cand.push_back(i);
  }
  std::stable_sort(cand.begin(), cand.end(), [&score](int a, int b) { return score[a] > score[b]; });
  std::vector<int>& grow = grow_;
  grow.clear();
  const bool merge = config_.merge_gap > 0.0;
  for (size_t j = 0; j < cand.size() && static_cast<int>(grow.size()) < (merge ? kMaxPieces : 3); ++j) {
    if (merge ? 2 * static_cast<int64_t>(score[cand[j]]) * k < min_px : 2 * score[cand[j]] < score[cand[0]]) break;
    grow.push_back(cand[j]);
  }
  accs_.assign(grow.size(), Accum());
  reserveRows(static_cast<int>(grow.size()) + 1, h);
  for (size_t j = 0; j < grow.size(); ++j) {
    rowsFor(accs_[j], static_cast<int>(j) + 1, h);
    growFrom(image, e, k, grow[j], static_cast<uint8_t>(j + 1), accs_[j]);
  }
  return finish(image, e);
}

bool BlobTracker::fringeLike(const Accum& a, int width) const {
  if (a.min_x == 0 || a.max_x == width - 1) return false;  // cut by the image's side: part of the target
  int64_t extent = 0;
  for (int y = a.min_y; y <= a.max_y; ++y) {
    if (a.rows[y] > 0) extent += a.row_x1[y] - a.row_x0[y] + 1;
  }
  // A line of at most 3 rows, or a hollow ring or scatter (less than 40 % of the span of its rows). A
  // thin sliver stays: the target beside an occluder that hides all but its edge.
  return a.max_y - a.min_y < 3 || 10 * a.n < 4 * extent;
}

Detection BlobTracker::finish(const cv::Mat& image, Encoding e) {
  const int w = image.cols, h = image.rows;
  // Pieces: the candidates of at least min_area, the largest first (candidate order among equals);
  // with merging, not the thin lines, slivers and rings that colour fringes and JPEG ringing make.
  const bool merge = config_.merge_gap > 0.0;
  const int min_px = minAreaPixels(w, h);
  pieces_.clear();
  piece_acc_.clear();
  for (size_t j = 0; j < accs_.size(); ++j) {
    const Accum& a = accs_[j];
    if (a.n < min_px || (merge && fringeLike(a, w))) continue;
    pieces_.push_back(Piece{a.min_x, a.min_y, a.max_x, a.max_y, a.n});
    piece_acc_.push_back(static_cast<int>(j));
  }
  std::vector<int>& order = stack_;
  order.resize(pieces_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [this](int a, int b) { return pieces_[a].n > pieces_[b].n; });
  sorted_pieces_.clear();
  sorted_acc_.clear();
  for (int i : order) {
    sorted_pieces_.push_back(pieces_[i]);
    sorted_acc_.push_back(piece_acc_[i]);
  }
  pieces_.swap(sorted_pieces_);
  piece_acc_.swap(sorted_acc_);
  if (!merge && pieces_.size() > 1) pieces_.resize(1);
  Detection d;
  d.image_width = w;
  d.image_height = h;
  if (!pieces_.empty()) {
    const int best = groupPieces();
    Accum all;
    rowsFor(all, 0, h);
    int count = 0;
    for (size_t p = 0; p < pieces_.size(); ++p) {
      if (group_[p] != best) continue;
      all.add(accs_[piece_acc_[p]]);
      ++count;
    }
    const TargetRows rows{all.min_y, all.max_y, all.rows, all.row_x0, all.row_x1};
    // A highlight stripe between the target's colour and the image border is the target's surface.
    if (merge) carryAcrossBorderHighlight(image, rows);
    all.toDetection(d, config_.size_min_row_pixels, merge);
    if (merge) {  // the size's top and bottom rows where the luma steps (JPEG's chroma bleeds beyond)
      RowRange span = sizeRows(all.rows + all.min_y, d.bbox.height, config_.size_min_row_pixels);
      span = lumaSizeRows(image, e, threshold_, rows, RowRange{span.top + all.min_y, span.bottom + all.min_y});
      d.size_height = span.bottom - span.top + 1;
    }
    d.pieces = count;
  }
  normaliseDetection(d);
  return d;
}

}  // namespace vision
}  // namespace yamabico_rl
