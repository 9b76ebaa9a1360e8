#include "yamabico_rl/vision/colour_calibration.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace yamabico_rl {
namespace vision {

namespace {

constexpr int kHueWindow = 20;  // [hue units] target pixels lie this close to the peak hue
constexpr int kMinValue = 30;   // darker pixels have no reliable hue

// Signed hue difference a - b in [-90, 90) (hue is circular with period 180).
int hueOffset(int a, int b) { return ((a - b + 270) % 180) - 90; }

struct Prepared {
  std::string name;
  cv::Mat hsv;
  cv::Rect roi;
  cv::Mat target;      // CV_8U over the ROI: 255 on the target's pixels
  cv::Mat background;  // CV_8U over the image: 255 away from the ROI
  int target_count = 0, background_count = 0;
};

struct Box {
  int hue_min, hue_max, sat_min, val_min;
};

int percentile(std::vector<int> v, double p) {
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::floor(p * static_cast<double>(v.size() - 1))));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

cv::Mat inBox(const cv::Mat& hsv, const Box& b) {
  cv::Mat m;
  cv::inRange(hsv, cv::Scalar(b.hue_min, b.sat_min, b.val_min), cv::Scalar(b.hue_max, 255, 255), m);
  return m;
}

}  // namespace

CalibrationResult calibrateColour(const std::vector<CalibrationImage>& images, const CalibrationOptions& o) {
  if (images.empty()) throw std::invalid_argument("colour calibration: no image");
  std::vector<Prepared> prep;
  int hist[180] = {};
  for (const CalibrationImage& im : images) {
    if (im.bgr.empty() || im.bgr.type() != CV_8UC3) {
      throw std::invalid_argument("colour calibration: '" + im.name + "' is not an 8-bit 3-channel image");
    }
    Prepared p;
    p.name = im.name;
    p.roi = im.roi & cv::Rect(0, 0, im.bgr.cols, im.bgr.rows);
    if (p.roi.area() <= 0) {
      std::ostringstream os;
      os << "colour calibration: the ROI " << im.roi.x << "," << im.roi.y << "," << im.roi.width << ","
         << im.roi.height << " lies outside '" << im.name << "' (" << im.bgr.cols << "x" << im.bgr.rows << ")";
      throw std::invalid_argument(os.str());
    }
    cv::cvtColor(im.bgr, p.hsv, cv::COLOR_BGR2HSV);
    const cv::Mat r = p.hsv(p.roi);
    for (int y = 0; y < r.rows; ++y) {
      const cv::Vec3b* q = r.ptr<cv::Vec3b>(y);
      for (int x = 0; x < r.cols; ++x) {
        if (q[x][1] >= o.min_saturation && q[x][2] >= kMinValue) ++hist[q[x][0]];
      }
    }
    // Background: everything outside the ROI grown by half its size on each side.
    const cv::Rect grown = cv::Rect(p.roi.x - p.roi.width / 2, p.roi.y - p.roi.height / 2, 2 * p.roi.width,
                                    2 * p.roi.height) &
                           cv::Rect(0, 0, im.bgr.cols, im.bgr.rows);
    p.background = cv::Mat(im.bgr.size(), CV_8U, cv::Scalar(255));
    p.background(grown).setTo(0);
    p.background_count = cv::countNonZero(p.background);
    prep.push_back(std::move(p));
  }
  // The target's colour: the peak of the hue histogram, smoothed over +-2 units (circular).
  int peak = -1;
  long best = 0;
  for (int h = 0; h < 180; ++h) {
    long s = 0;
    for (int d = -2; d <= 2; ++d) s += hist[(h + d + 180) % 180];
    if (s > best) {
      best = s;
      peak = h;
    }
  }
  if (peak < 0) {
    throw std::invalid_argument("colour calibration: no pixel in the ROIs has a colour (saturation >= " +
                                std::to_string(o.min_saturation) +
                                "): draw the ROI on the target, not on a highlight or the background");
  }
  // Its pixels, and the values the box is made of.
  std::vector<int> offsets, sats, vals;
  CalibrationResult res;
  for (Prepared& p : prep) {
    const cv::Mat r = p.hsv(p.roi);
    p.target = cv::Mat(r.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < r.rows; ++y) {
      const cv::Vec3b* q = r.ptr<cv::Vec3b>(y);
      uint8_t* t = p.target.ptr<uint8_t>(y);
      for (int x = 0; x < r.cols; ++x) {
        if (q[x][1] < o.min_saturation || q[x][2] < kMinValue) continue;
        const int d = hueOffset(q[x][0], peak);
        if (std::abs(d) > kHueWindow) continue;
        t[x] = 255;
        offsets.push_back(d);
        sats.push_back(q[x][1]);
        vals.push_back(q[x][2]);
      }
    }
    p.target_count = cv::countNonZero(p.target);
    const double share = static_cast<double>(p.target_count) / p.roi.area();
    if (share < 0.3) {
      std::ostringstream os;
      os << p.name << ": only " << std::lround(100 * share) << " % of the ROI has the target's colour (hue "
         << peak << "): is the ROI on the target?";
      res.warnings.push_back(os.str());
    }
  }
  const int lo_off = percentile(offsets, o.low_percentile), hi_off = percentile(offsets, 1.0 - o.low_percentile);
  if (peak + lo_off < 0 || peak + hi_off > 179) {
    throw std::invalid_argument("colour calibration: the target's hues (" + std::to_string((peak + lo_off + 180) % 180) +
                                " .. " + std::to_string((peak + hi_off) % 180) +
                                ") straddle red (hue 0 = 180): one HSV box cannot hold them");
  }
  auto boxFor = [&](int hue_margin, double sat_pct, double val_pct, double sat_margin, double val_margin) {
    Box b;
    b.hue_min = std::max(0, peak + lo_off - hue_margin);
    b.hue_max = std::min(179, peak + hi_off + hue_margin);
    b.sat_min = std::clamp(static_cast<int>(std::floor(sat_margin * percentile(sats, sat_pct))), 1, 255);
    b.val_min = std::clamp(static_cast<int>(std::floor(val_margin * percentile(vals, val_pct))), 1, 255);
    return b;
  };
  struct Eval {
    Box box;
    double coverage, outside;
    std::vector<CalibrationImageStats> images;
  };
  auto evaluate = [&](const Box& b) {
    Eval e{b, 0.0, 0.0, {}};
    long in_target = 0, targets = 0, in_background = 0, backgrounds = 0;
    for (const Prepared& p : prep) {
      const cv::Mat m = inBox(p.hsv, b);
      CalibrationImageStats s;
      s.name = p.name;
      s.target_pixels = p.target_count;
      const int t = cv::countNonZero(m(p.roi) & p.target);
      const int g = cv::countNonZero(m & p.background);
      s.coverage = p.target_count ? static_cast<double>(t) / p.target_count : 0.0;
      s.outside = p.background_count ? static_cast<double>(g) / p.background_count : 0.0;
      in_target += t;
      targets += p.target_count;
      in_background += g;
      backgrounds += p.background_count;
      e.images.push_back(s);
    }
    e.coverage = targets ? static_cast<double>(in_target) / targets : 0.0;
    e.outside = backgrounds ? static_cast<double>(in_background) / backgrounds : 0.0;
    return e;
  };
  // From the widest box to tighter ones: the first that keeps the background out and the target in.
  const double p = o.low_percentile;
  std::vector<Eval> tried;
  tried.push_back(evaluate(boxFor(o.hue_margin, p, p, o.sat_margin, o.val_margin)));
  tried.push_back(evaluate(boxFor(o.hue_margin, p, p, 1.0, std::max(o.val_margin, 0.8))));
  tried.push_back(evaluate(boxFor(std::max(0, o.hue_margin - 2), std::max(p, 0.05), std::max(p, 0.05), 1.0, 0.9)));
  tried.push_back(evaluate(boxFor(0, std::max(p, 0.1), std::max(p, 0.1), 1.0, 1.0)));
  tried.push_back(evaluate(boxFor(0, std::max(p, 0.2), std::max(p, 0.2), 1.0, 1.0)));
  const Eval* chosen = nullptr;
  for (const Eval& e : tried) {
    if (e.outside <= o.max_outside && e.coverage >= o.min_coverage) {
      chosen = &e;
      break;
    }
  }
  if (!chosen) {
    // The widest box, unless a tighter one that keeps the target halves what it takes of the
    // background (what no box removes is an object of the target's colour, not the box's fault).
    chosen = &tried.front();
    for (const Eval& e : tried) {
      if (e.coverage >= o.min_coverage && e.outside < 0.5 * chosen->outside) chosen = &e;
    }
    std::ostringstream os;
    os.precision(2);
    os << "the box also takes " << std::fixed << 100 * chosen->outside
       << " % of the pixels away from the ROIs (no box keeps " << std::lround(100 * o.min_coverage)
       << " % of the target and less than " << 100 * o.max_outside
       << " %): another object of the target's colour in view? Look at the masks";
    res.warnings.push_back(os.str());
  }
  res.hue_min = chosen->box.hue_min;
  res.hue_max = chosen->box.hue_max;
  res.sat_min = chosen->box.sat_min;
  res.val_min = chosen->box.val_min;
  res.sat_max = res.val_max = 255;
  res.hue_peak = peak;
  res.target_pixels = static_cast<int>(offsets.size());
  res.coverage = chosen->coverage;
  res.outside = chosen->outside;
  res.images = chosen->images;
  for (const Prepared& q : prep) {
    if (q.background_count == 0) res.warnings.push_back(q.name + ": the ROI covers the image, no background to check");
  }
  return res;
}

TrackerConfig withCalibration(TrackerConfig c, const CalibrationResult& r) {
  c.hue_min = r.hue_min;
  c.hue_max = r.hue_max;
  c.sat_min = r.sat_min;
  c.sat_max = r.sat_max;
  c.val_min = r.val_min;
  c.val_max = r.val_max;
  c.check();
  return c;
}

cv::Mat calibrationMask(const cv::Mat& bgr, const CalibrationResult& r) {
  cv::Mat hsv, m;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(r.hue_min, r.sat_min, r.val_min), cv::Scalar(r.hue_max, r.sat_max, r.val_max), m);
  return m;
}

}  // namespace vision
}  // namespace yamabico_rl
