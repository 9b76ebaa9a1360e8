#include "yamabico_rl/vision/blob_tracker.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "yamabico_rl/common/params.h"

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

int sizeHeight(const int* counts, int rows, int min_row_pixels) {
  int widest = 0;
  for (int i = 0; i < rows; ++i) widest = std::max(widest, counts[i]);
  const int q = widest < 4 * min_row_pixels ? 1 : min_row_pixels;
  int first = -1, last = -1;
  for (int i = 0; i < rows; ++i) {
    if (counts[i] >= q) {
      if (first < 0) first = i;
      last = i;
    }
  }
  return first < 0 ? 0 : last - first + 1;
}

void checkTrackerImage(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("the tracker got an empty image");
  if (image.type() != CV_8UC3) {
    throw std::invalid_argument("the tracker takes 8-bit 3-channel images (bgr8 or rgb8), got OpenCV type " +
                                std::to_string(image.type()) + " with " + std::to_string(image.channels()) +
                                " channel(s)");
  }
}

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

int minAreaPixelsFor(const TrackerConfig& c, int width, int height) {
  return std::max(1, static_cast<int>(std::lround(c.min_area * static_cast<double>(width) * height)));
}

inline uint32_t packPixel(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16);
}
}  // namespace

// ---------------------------------------------------------------------------------------------------------
// BlobTracker

struct BlobTracker::Accum {
  int64_t n = 0, sx = 0, sy = 0;
  int min_x = INT_MAX, max_x = -1, min_y = INT_MAX, max_y = -1;
  int* rows = nullptr;  // pixels per image row (image height entries, zeroed by the owner)

  void addRun(int y, int x0, int x1) {  // pixels [x0, x1) of row y
    const int64_t len = x1 - x0;
    n += len;
    rows[y] += static_cast<int>(len);
    sx += static_cast<int64_t>(x0 + x1 - 1) * len / 2;
    sy += len * y;
    min_x = std::min(min_x, x0);
    max_x = std::max(max_x, x1 - 1);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
  void addBlock(int x0, int y0, int x1, int y1) {  // the whole block [x0, x1) x [y0, y1)
    const int64_t w = x1 - x0, h = y1 - y0;
    n += w * h;
    for (int y = y0; y < y1; ++y) rows[y] += static_cast<int>(w);
    sx += h * (static_cast<int64_t>(x0 + x1 - 1) * w / 2);
    sy += w * (static_cast<int64_t>(y0 + y1 - 1) * h / 2);
    min_x = std::min(min_x, x0);
    max_x = std::max(max_x, x1 - 1);
    min_y = std::min(min_y, y0);
    max_y = std::max(max_y, y1 - 1);
  }
  void toDetection(Detection& d, int min_row_pixels) const {
    d.visible = true;
    d.area = static_cast<int>(n);
    d.cx = static_cast<double>(sx) / static_cast<double>(n);
    d.cy = static_cast<double>(sy) / static_cast<double>(n);
    d.bbox = cv::Rect(min_x, min_y, max_x - min_x + 1, max_y - min_y + 1);
    d.size_height = sizeHeight(rows + min_y, d.bbox.height, min_row_pixels);
  }
};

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

Detection BlobTracker::detectFull(const cv::Mat& image, Encoding e) {
  const int w = image.cols, h = image.rows;
  pixel_runs_.clear();
  for (int y = 0; y < h; ++y) scanRow(image, e, y, pixel_runs_);
  labelRuns(pixel_runs_);
  const int n = static_cast<int>(pixel_runs_.size());
  // Area per component (at its root); the largest wins, the raster-first of equals.
  stack_.assign(n, 0);
  for (int i = 0; i < n; ++i) stack_[parent_[i]] += pixel_runs_[i].pixels;
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (parent_[i] == i && (best < 0 || stack_[i] > stack_[best])) best = i;
  }
  Detection d;
  d.image_width = w;
  d.image_height = h;
  if (best >= 0 && stack_[best] >= minAreaPixels(w, h)) {
    Accum acc;
    row_counts_[0].assign(h, 0);
    acc.rows = row_counts_[0].data();
    for (int i = best; i < n; ++i) {
      if (parent_[i] == best) acc.addRun(pixel_runs_[i].row, pixel_runs_[i].x0, pixel_runs_[i].x1);
    }
    acc.toDetection(d, config_.size_min_row_pixels);
  }
  normaliseDetection(d);
  return d;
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
        if (v != mark) return;  // an earlier candidate's growth reached this blob: it is part of that one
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

  // Candidates: the component with the most sampled pixels and up to two others with at least half
  // as many (their full-resolution areas may come out in another order).
  std::vector<int>& score = row_start_;
  score.assign(n, 0);
  for (int i = 0; i < n; ++i) score[parent_[i]] += cell_runs_[i].pixels;
  int cand[3] = {-1, -1, -1};
  for (int i = 0; i < n; ++i) {
    if (parent_[i] != i) continue;
    for (int j = 0; j < 3; ++j) {
      if (cand[j] < 0 || score[i] > score[cand[j]]) {
        for (int m = 2; m > j; --m) cand[m] = cand[m - 1];
        cand[j] = i;
        break;
      }
    }
  }
  Accum best;
  for (int j = 0; j < 3; ++j) {
    if (cand[j] < 0 || 2 * score[cand[j]] < score[cand[0]]) break;
    Accum acc;
    row_counts_[j].assign(h, 0);
    acc.rows = row_counts_[j].data();
    growFrom(image, e, k, cand[j], static_cast<uint8_t>(j + 1), acc);
    if (acc.n > best.n) best = acc;
  }
  Detection d;
  d.image_width = w;
  d.image_height = h;
  if (best.n > 0 && best.n >= minAreaPixels(w, h)) best.toDetection(d, config_.size_min_row_pixels);
  normaliseDetection(d);
  return d;
}

// ---------------------------------------------------------------------------------------------------------
// PlainHsvTracker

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
