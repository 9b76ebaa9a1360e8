#include "yamabico_rl/vision/colour_threshold.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace yamabico_rl {
namespace vision {

Encoding parseEncoding(const std::string& name) {
  if (name == "bgr8") return Encoding::Bgr8;
  if (name == "rgb8") return Encoding::Rgb8;
  throw std::invalid_argument("unsupported image encoding '" + name + "': the tracker takes 'bgr8' or 'rgb8'");
}

const char* encodingName(Encoding e) { return e == Encoding::Bgr8 ? "bgr8" : "rgb8"; }

namespace {
constexpr int kShift = 12;  // OpenCV's hsv_shift
constexpr int kHalf = 1 << (kShift - 1);

// OpenCV's 8-bit BGR2HSV fixed-point tables (hue range 180).
struct DivTables {
  int sdiv[256];
  int hdiv[256];
  DivTables() {
    sdiv[0] = hdiv[0] = 0;
    for (int i = 1; i < 256; ++i) {
      sdiv[i] = cvRound((255 << kShift) / (1.0 * i));
      hdiv[i] = cvRound((180 << kShift) / (6.0 * i));
    }
  }
};

const DivTables& divTables() {
  static const DivTables t;
  return t;
}

inline int saturation(int diff, int v, const DivTables& t) { return (diff * t.sdiv[v] + kHalf) >> kShift; }

inline int hue(int num, int diff, const DivTables& t) {
  int h = (num * t.hdiv[diff] + kHalf) >> kShift;  // arithmetic shift, as in OpenCV
  if (h < 0) h += 180;
  return h;
}
}  // namespace

HsvThreshold::HsvThreshold(int hue_min, int hue_max, int sat_min, int sat_max, int val_min, int val_max) {
  const DivTables& t = divTables();
  // Saturation: for a fixed V it does not decrease with diff = V - min, so the accepted diffs form one interval.
  for (int v = 0; v < 256; ++v) {
    int lo = 1, hi = 0;
    if (v >= val_min && v <= val_max) {
      for (int diff = 0; diff <= v; ++diff) {
        const int s = saturation(diff, v, t);
        if (s >= sat_min && s <= sat_max) {
          if (lo > hi) lo = diff;
          hi = diff;
        } else if (lo <= hi) {
          break;
        }
      }
    }
    diff_lo_[v] = static_cast<int16_t>(lo);
    diff_hi_[v] = static_cast<int16_t>(hi);
  }
  // Hue: for a fixed diff the numerator n runs over [-diff, 5 diff]; the rounded hue grows with n except
  // for the jump where negative hues wrap to 180 + h, so the accepted n form at most two intervals.
  for (int diff = 0; diff < 256; ++diff) {
    HueRange r;
    int runs = 0;
    bool in_run = false;
    for (int num = -diff; num <= 5 * diff; ++num) {
      const int h = hue(num, diff, t);
      const bool ok = h >= hue_min && h <= hue_max;
      if (ok && !in_run) {
        ++runs;
        if (runs == 1) r.lo1 = r.hi1 = static_cast<int16_t>(num);
        else if (runs == 2) r.lo2 = r.hi2 = static_cast<int16_t>(num);
        else throw std::logic_error("HsvThreshold: hue interval is not a union of two runs");
      } else if (ok) {
        (runs == 1 ? r.hi1 : r.hi2) = static_cast<int16_t>(num);
      }
      in_run = ok;
    }
    hue_[diff] = r;
  }
  // Prefilter (a necessary condition of the exact test, see the header): with s = round(255 d / V)
  // up to OpenCV's rounding, s >= sat_min implies 255 d >= (sat_min - 1) V. A hue box inside [1, 59]
  // needs blue strictly below red and green (blue = min gives hue 0 or >= 150 in the red sector;
  // blue >= red gives hue >= 60 in the green sector; hues >= 120 in the blue one).
  pre_val_min_ = val_min;
  pre_val_max_ = val_max;
  pre_sat_ = std::max(0, sat_min - 1);
  pre_blue_min_ = hue_min >= 1 && hue_max <= 59;
}

namespace {
inline uint32_t packPixel(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16);
}
}  // namespace

template <Encoding E>
void HsvThreshold::rowRunsT(const uint8_t* row, int width, std::vector<Span>& out) const {
  int open = -1;             // start of the run being built
  uint32_t last = 0xffffffffu;  // last colour given the exact test (flat regions repeat it)
  bool last_in = false;
  auto test = [&](const uint8_t* p) {
    const uint32_t c = packPixel(p);
    if (c != last) {
      last = c;
      last_in = containsPixel(p, E);
    }
    return last_in;
  };
  auto set = [&](int x, bool in) {
    if (in) {
      if (open < 0) open = x;
    } else if (open >= 0) {
      out.push_back(Span{open, x});
      open = -1;
    }
  };
  int x = 0;
#if CV_SIMD128
  {
    using namespace cv;
    const v_uint8x16 vlo = v_setall_u8(static_cast<uchar>(pre_val_min_));
    const v_uint8x16 vhi = v_setall_u8(static_cast<uchar>(pre_val_max_));
    const v_uint16x8 k255 = v_setall_u16(255), ksat = v_setall_u16(static_cast<ushort>(pre_sat_));
    uint8_t pattern[48];  // 16 pixels of the colour of the last uniform block
    uint32_t pattern_colour = 0xffffffffu;
    bool pattern_in = false;
    for (; x + 16 <= width; x += 16) {
      const uint8_t* p = row + 3 * x;
      // Flat-shaded regions: the same 16 pixels as the last uniform block cost one 48-byte compare.
      if (packPixel(p) == pattern_colour && std::memcmp(p, pattern, 48) == 0) {
        set(x, pattern_in);
        continue;
      }
      v_uint8x16 c0, c1, c2;
      v_load_deinterleave(p, c0, c1, c2);
      const v_uint8x16 b = E == Encoding::Bgr8 ? c0 : c2;
      const v_uint8x16 r = E == Encoding::Bgr8 ? c2 : c0;
      const v_uint8x16 v = v_max(b, v_max(c1, r));
      const v_uint8x16 diff = v - v_min(b, v_min(c1, r));
      v_uint8x16 cand = (v >= vlo) & (v <= vhi);
      if (pre_blue_min_) cand = cand & (b < c1) & (b < r);
      v_uint16x8 d0, d1, v0, v1;
      v_expand(diff, d0, d1);
      v_expand(v, v0, v1);
      cand = cand & v_pack((d0 * k255) >= (v0 * ksat), (d1 * k255) >= (v1 * ksat));
      const int m = v_signmask(cand);
      // Sixteen pixels of one colour (flat-shaded regions): one test for all.
      if (p[0] == p[45] && p[1] == p[46] && p[2] == p[47] &&
          v_signmask((c0 == v_setall_u8(p[0])) & (c1 == v_setall_u8(p[1])) & (c2 == v_setall_u8(p[2]))) == 0xffff) {
        pattern_in = m != 0 && test(p);
        pattern_colour = packPixel(p);
        std::memcpy(pattern, p, 48);
        set(x, pattern_in);
        continue;
      }
      if (m == 0) {
        set(x, false);
        continue;
      }
      for (int i = 0; i < 16; ++i) set(x + i, ((m >> i) & 1) && test(p + 3 * i));
    }
  }
#endif
  for (; x < width; ++x) set(x, test(row + 3 * x));
  if (open >= 0) out.push_back(Span{open, width});
}

void HsvThreshold::rowRuns(const uint8_t* row, int width, Encoding e, std::vector<Span>& out) const {
  if (e == Encoding::Bgr8) rowRunsT<Encoding::Bgr8>(row, width, out);
  else rowRunsT<Encoding::Rgb8>(row, width, out);
}

void HsvThreshold::mask(const cv::Mat& image, Encoding e, cv::Mat& out) const {
  CV_Assert(image.type() == CV_8UC3);
  out.create(image.rows, image.cols, CV_8U);
  out.setTo(0);
  std::vector<Span> spans;
  for (int y = 0; y < image.rows; ++y) {
    spans.clear();
    rowRuns(image.ptr<uint8_t>(y), image.cols, e, spans);
    uint8_t* m = out.ptr<uint8_t>(y);
    for (const Span& s : spans) std::fill(m + s.x0, m + s.x1, uint8_t(255));
  }
}

}  // namespace vision
}  // namespace yamabico_rl
