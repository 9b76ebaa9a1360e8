#include "yamabico_rl/vision/camera_like_scene.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "yamabico_rl/common/seeds.h"

namespace yamabico_rl {
namespace vision {

namespace {

// Random streams of the two splits (common/seeds.h: one seed, one stream per use).
constexpr uint64_t kStreamTuning = 30;
constexpr uint64_t kStreamHeldOut = 31;
constexpr int kSuper = 2;  // drawn at twice the resolution, area-averaged down

const char* const kConditionNames[kNumCameraConditions] = {
    "no_target",        "edge",          "highlight", "glare",          "band",          "pole",
    "side_occluder",    "colour_distractor", "yellow_distractor", "second_target", "colour_cast",
    "gain",             "vignette",      "blur",      "motion_blur",    "noise",         "jpeg"};

// Materials (BGR as a camera sees them under white light), disjoint between the splits. None of the
// non-target colours enters the default HSV box over the camera's range of exposure and casts (more
// than a few per cent of noisy pixels at the extremes): orange is red enough not to clip to yellow when
// overexposed, lime green enough, cream and brown far enough in saturation and hue.
struct Materials {
  std::vector<cv::Vec3b> paints, walls, floors, others, occluders;
};

const Materials& materials(CameraSplit split) {
  static const Materials tuning{
      {{20, 210, 235}, {0, 190, 230}, {40, 215, 220}, {15, 225, 240}},
      {{235, 235, 235}, {205, 210, 215}, {210, 228, 235}},
      {{90, 100, 110}, {70, 72, 75}, {35, 55, 110}},
      {{0, 100, 255}, {30, 30, 220}, {0, 255, 140}, {40, 200, 40}, {215, 240, 245}, {160, 70, 40}, {30, 50, 110},
       {245, 245, 245}},
      {{160, 70, 40}, {60, 60, 60}, {30, 30, 200}, {230, 230, 230}, {30, 50, 100}}};
  static const Materials held_out{
      {{30, 205, 225}, {0, 215, 235}, {25, 230, 235}, {10, 185, 225}},
      {{225, 230, 232}, {200, 215, 205}, {215, 220, 228}},
      {{100, 108, 112}, {40, 50, 90}, {60, 62, 70}},
      {{20, 105, 240}, {50, 40, 200}, {10, 240, 130}, {60, 170, 60}, {205, 232, 240}, {170, 90, 50}, {40, 60, 120},
       {20, 20, 20}},
      {{140, 80, 60}, {80, 80, 80}, {40, 40, 160}, {210, 210, 215}, {40, 60, 110}}};
  return split == CameraSplit::Tuning ? tuning : held_out;
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed) {}
  double u() { return std::uniform_real_distribution<double>(0.0, 1.0)(g_); }
  double range(double a, double b) { return a + (b - a) * u(); }
  double logRange(double a, double b) { return std::exp(range(std::log(a), std::log(b))); }
  bool chance(double p) { return u() < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(g_)];
  }
  std::mt19937_64& engine() { return g_; }

 private:
  std::mt19937_64 g_;
};

inline float toLinear(uint8_t c) { return std::pow(c / 255.0f, 2.2f); }
cv::Vec3f linear(const cv::Vec3b& c) { return {toLinear(c[0]), toLinear(c[1]), toLinear(c[2])}; }

// A smooth random field around 1 (amplitude a) of the given size: a coarse grid resized cubically.
cv::Mat smoothField(Rng& rng, cv::Size size, int gx, int gy, double a) {
  cv::Mat grid(gy, gx, CV_32F);
  for (int y = 0; y < gy; ++y) {
    for (int x = 0; x < gx; ++x) grid.at<float>(y, x) = static_cast<float>(1.0 + a * (2.0 * rng.u() - 1.0));
  }
  cv::Mat out;
  cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

// A cylinder's silhouette: normalised centre column, lowest row, height, width, rim curvature.
struct Cylinder {
  double cx, bottom, height, width, curve;
};

struct Light {
  double azimuth;   // [rad] of the light, seen from the camera (0: from the camera)
  double ambient;   // [-] share of light on the side facing away
  bool highlight = false;
  double hl_angle = 0, hl_width = 0, hl_strength = 0;  // normal angle [rad], width [rad], peak [linear]
  double hl_from = 0, hl_to = 1;                       // rows of the stripe, as fractions of the height
};

// Draws a shaded cylinder into `img` (CV_32FC3 linear, kSuper scale) and into `mask` when given.
void drawCylinder(cv::Mat& img, cv::Mat* mask, const Cylinder& c, const cv::Vec3f& paint, const Light& l) {
  const int w2 = img.cols, h2 = img.rows;
  const double w = c.width * w2, cx = c.cx * w2;
  const double bottom = c.bottom * h2, top = bottom - c.height * h2 + 1.0;
  const double curve = c.curve * w;
  const int x0 = std::max(0, static_cast<int>(std::ceil(cx - w / 2)));
  const int x1 = std::min(w2 - 1, static_cast<int>(std::floor(cx + w / 2 - 1e-9)));
  for (int x = x0; x <= x1; ++x) {
    const double t = std::clamp((x + 0.5 - cx) / (w / 2), -1.0, 1.0);
    const double theta = std::asin(t);
    const double sag = curve * (1.0 - std::sqrt(1.0 - t * t));
    const int ya = std::max(0, static_cast<int>(std::lround(top + sag)));
    const int yb = std::min(h2 - 1, static_cast<int>(std::lround(bottom - sag)));
    const double diffuse = l.ambient + (1.0 - l.ambient) * std::max(0.0, std::cos(theta - l.azimuth));
    double spec = 0.0;
    if (l.highlight) {
      const double d = (theta - l.hl_angle) / l.hl_width;
      spec = l.hl_strength * std::exp(-0.5 * d * d);
    }
    for (int y = ya; y <= yb; ++y) {
      const double f = (y - top) / std::max(1.0, bottom - top);  // 0 top .. 1 bottom
      const double shade = diffuse * (1.0 - 0.1 * f);             // lit from above: a little darker below
      double s = 0.0;
      if (spec > 0.0) {
        // The stripe over rows [hl_from, hl_to] of the height, fading out over 4 % of the height.
        const double fade = 0.04;
        const double in = std::min(std::clamp((f - l.hl_from) / fade, 0.0, 1.0), std::clamp((l.hl_to - f) / fade, 0.0, 1.0));
        s = spec * in;
      }
      cv::Vec3f& p = img.at<cv::Vec3f>(y, x);
      for (int ch = 0; ch < 3; ++ch) p[ch] = static_cast<float>(paint[ch] * shade + s);
      if (mask) mask->at<uint8_t>(y, x) = 255;
    }
  }
}

cv::Rect toPixels(double x0, double y0, double x1, double y1, int w, int h) {
  const int a = static_cast<int>(std::lround(x0 * w)), b = static_cast<int>(std::lround(y0 * h));
  const int c = static_cast<int>(std::lround(x1 * w)), d = static_cast<int>(std::lround(y1 * h));
  return cv::Rect(a, b, std::max(0, c - a), std::max(0, d - b)) & cv::Rect(0, 0, w, h);
}

void fillRect(cv::Mat& img, const cv::Rect& r, const cv::Vec3f& c) {
  if (r.area() > 0) img(r).setTo(cv::Scalar(c[0], c[1], c[2]));
}

// A plain box or an ellipse of one colour with a little shading (normalised rectangle).
void drawObject(cv::Mat& img, Rng& rng, double x0, double y0, double x1, double y1, const cv::Vec3f& colour) {
  const cv::Rect r = toPixels(x0, y0, x1, y1, img.cols, img.rows);
  if (r.area() <= 0) return;
  const double shade = rng.range(0.7, 1.0);
  const cv::Vec3f c = colour * static_cast<float>(shade);
  if (rng.chance(0.5)) {
    fillRect(img, r, c);
  } else {
    cv::ellipse(img, cv::Point(r.x + r.width / 2, r.y + r.height / 2), cv::Size(r.width / 2, r.height / 2), 0, 0, 360,
                cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
  }
}

// The silhouette's box in normalised coordinates (x0, y0, x1, y1).
struct Box {
  double x0, y0, x1, y1;
  double gapX(const Box& o) const { return std::max(o.x0 - x1, x0 - o.x1); }
};
Box boxOf(const Cylinder& c) {
  return {c.cx - c.width / 2, c.bottom - c.height, c.cx + c.width / 2, c.bottom};
}

}  // namespace

const char* splitName(CameraSplit split) { return split == CameraSplit::Tuning ? "tuning" : "held-out"; }

CameraSplit parseSplit(const std::string& name) {
  if (name == "tuning") return CameraSplit::Tuning;
  if (name == "held-out" || name == "heldout") return CameraSplit::HeldOut;
  throw std::invalid_argument("unknown split '" + name + "' (expected 'tuning' or 'held-out')");
}

const char* conditionName(int condition) {
  return condition >= 0 && condition < kNumCameraConditions ? kConditionNames[condition] : "?";
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Right: return "right";
    case Verdict::Missed: return "missed";
    case Verdict::FalseDetection: return "false detection";
    case Verdict::CentreOff: return "centre";
    case Verdict::SizeOff: return "size";
    case Verdict::CentreAndSizeOff: return "centre and size";
  }
  return "?";
}

Verdict judge(const CameraLikeTruth& truth, bool visible, double cx_norm, double size_measure, double tol_x,
              double tol_size) {
  if (truth.visible != visible) return truth.visible ? Verdict::Missed : Verdict::FalseDetection;
  if (!visible) return Verdict::Right;
  const bool centre = std::fabs(cx_norm - truth.cx_norm) <= tol_x;
  const bool size = std::fabs(size_measure - truth.size_measure) <= tol_size;
  if (centre && size) return Verdict::Right;
  return !centre && !size ? Verdict::CentreAndSizeOff : (centre ? Verdict::SizeOff : Verdict::CentreOff);
}

CameraLikeScenes::CameraLikeScenes(CameraSplit split, uint64_t seed, int width, int height)
    : split_(split), seed_(seed), width_(width), height_(height) {
  if (width < 32 || height < 32 || width > 2048 || height > 2048) {
    throw std::invalid_argument("camera-like scenes: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 32 .. 2048 px");
  }
}

CameraLikeFrame CameraLikeScenes::frame(uint64_t index) const {
  Rng rng(streamSeed(seed_, index, split_ == CameraSplit::Tuning ? kStreamTuning : kStreamHeldOut));
  const Materials& m = materials(split_);
  const int W = width_, H = height_, W2 = kSuper * W, H2 = kSuper * H;
  const double scale = W / 320.0;  // blur and motion lengths are given for 320 px wide images
  CameraLikeFrame f;
  auto set = [&f](int c) { f.conditions |= 1u << c; };

  // --- The room: a shaded wall above the horizon, a textured floor below it -----------------------
  cv::Mat img(H2, W2, CV_32FC3);
  const double horizon = rng.range(0.25, 0.45);
  const int hrow = static_cast<int>(std::lround(horizon * H2));
  {
    const cv::Vec3f wall = linear(rng.pick(m.walls)) * static_cast<float>(rng.range(0.75, 1.0));
    const cv::Vec3f floor = linear(rng.pick(m.floors)) * static_cast<float>(rng.range(0.8, 1.1));
    const cv::Mat wall_light = smoothField(rng, cv::Size(W2, std::max(1, hrow)), 5, 3, 0.12);
    const cv::Mat floor_light = smoothField(rng, cv::Size(W2, std::max(1, H2 - hrow)), 6, 3, 0.15);
    const double grain = rng.range(0.0, 0.12);
    const cv::Mat grain_field = smoothField(rng, cv::Size(W2, std::max(1, H2 - hrow)), std::max(2, W2 / 6),
                                            std::max(2, (H2 - hrow) / 3), grain);
    for (int y = 0; y < H2; ++y) {
      cv::Vec3f* p = img.ptr<cv::Vec3f>(y);
      for (int x = 0; x < W2; ++x) {
        if (y < hrow) {
          p[x] = wall * wall_light.at<float>(y, x);
        } else {
          p[x] = floor * (floor_light.at<float>(y - hrow, x) * grain_field.at<float>(y - hrow, x));
        }
      }
    }
    if (rng.chance(0.5)) {  // a baseboard
      const double bh = rng.range(0.01, 0.03);
      fillRect(img, toPixels(0, horizon - bh, 1, horizon, W2, H2), linear(rng.pick(m.occluders)) * 0.8f);
    }
  }

  // --- The target and what is around it ----------------------------------------------------------------
  const bool present = !rng.chance(0.08);
  if (!present) set(kCondNoTarget);
  Cylinder t{};
  t.height = 0.12 + 0.98 * std::pow(rng.u(), 1.4);
  t.width = 0.6 * t.height * rng.range(0.92, 1.08);
  t.curve = rng.range(0.03, 0.1);
  t.bottom = std::max(horizon + 0.04, 0.45 + 0.5 * t.height + rng.range(-0.04, 0.04));
  if (rng.chance(0.2)) {
    // Cut by the left or right edge, 30 .. 80 % of its width in the image.
    const double frac = rng.range(0.3, 0.8);
    t.cx = rng.chance(0.5) ? -t.width / 2 + frac * t.width : 1.0 + t.width / 2 - frac * t.width;
  } else {
    t.cx = rng.range(std::min(0.5, t.width / 2 + 0.02), std::max(0.5, 1.0 - t.width / 2 - 0.02));
  }
  if (present && (t.cx - t.width / 2 < 0.0 || t.cx + t.width / 2 > 1.0)) set(kCondEdge);
  f.paint = paint_override_ ? paint_ : rng.pick(m.paints);
  const cv::Vec3f paint = linear(f.paint);
  Light light;
  light.azimuth = rng.range(-70.0, 70.0) * M_PI / 180.0;
  light.ambient = rng.range(0.3, 0.6);
  if (rng.chance(0.45)) {
    light.highlight = true;
    light.hl_angle = std::clamp(light.azimuth / 2 + rng.range(-5.0, 5.0) * M_PI / 180.0, -65 * M_PI / 180, 65 * M_PI / 180);
    light.hl_width = rng.range(2.0, 8.0) * M_PI / 180.0;
    light.hl_strength = rng.range(0.6, 1.6);
    if (rng.chance(0.3)) {  // over part of the height only
      light.hl_from = rng.range(0.0, 0.5);
      light.hl_to = light.hl_from + rng.range(0.2, 0.5);
    }
  }
  // An obstacle hiding it from one side (drawn later): its inner edge leaves at least a quarter of the
  // target's width in view (with the image border), so a part of the target is always seen.
  const double left = t.cx - t.width / 2, right = t.cx + t.width / 2;
  const double vis0 = std::max(0.0, left), vis1 = std::min(1.0, right);
  bool side = present && rng.chance(0.2);
  const bool side_left = rng.chance(0.5);
  double side_edge = 0.0;
  if (side) {
    const double lo = side_left ? std::max(vis0 + 0.05 * t.width, left + 0.2 * t.width)
                                : std::max(vis0 + 0.25 * t.width, right - 0.6 * t.width);
    const double hi = side_left ? std::min(left + 0.6 * t.width, vis1 - 0.25 * t.width)
                                : std::min(right - 0.2 * t.width, vis1 - 0.05 * t.width);
    side = lo < hi;
    side_edge = side ? rng.range(lo, hi) : 0.0;
  }
  const double visible_width = side ? (side_left ? vis1 - side_edge : side_edge - vis0) : vis1 - vis0;
  const double visible_area = visible_width * std::min(t.height, 1.0);
  const Box tb = boxOf(t);
  std::vector<Box> taken{tb};
  auto free_place = [&](const Box& b, double min_gap) {
    for (const Box& o : taken) {
      if (b.gapX(o) < min_gap) return false;
    }
    return b.x1 > 0.02 && b.x0 < 0.98;
  };

  // Objects of other colours, behind everything else.
  if (rng.chance(0.5)) {
    set(kCondColourDistractor);
    const int n = 1 + static_cast<int>(rng.u() * 3);
    for (int i = 0; i < n; ++i) {
      const double w = rng.range(0.04, 0.3), h = rng.range(0.04, 0.3);
      const double x = rng.range(-0.05, 1.0), y = rng.range(horizon - 0.25, 0.95);
      drawObject(img, rng, x, y, x + w, y + h, linear(rng.pick(m.others)));
    }
  }
  // Glare beside the target: a bright, unsaturated patch touching its side (on the wall or the floor).
  if (present && rng.chance(0.2)) {
    set(kCondGlare);
    const double gw = rng.range(0.2, 0.5) * t.width, gh = rng.range(0.15, 0.5) * t.height;
    const bool left = rng.chance(0.5);
    const double gx = left ? t.cx - t.width / 2 - gw / 2 : t.cx + t.width / 2 + gw / 2;
    const double gy = t.bottom - rng.range(0.0, 0.7) * t.height;
    const float level = static_cast<float>(rng.range(0.9, 1.6));
    cv::ellipse(img, cv::Point(static_cast<int>(gx * W2), static_cast<int>(gy * H2)),
                cv::Size(std::max(1, static_cast<int>(gw / 2 * W2)), std::max(1, static_cast<int>(gh / 2 * H2))), 0, 0,
                360, cv::Scalar(level, level, level), cv::FILLED);
  }
  // A smaller yellow object, or a second (farther) target, well apart from the target.
  if (present && rng.chance(0.15)) {
    const double area_max = 0.35 * visible_area;
    for (int attempt = 0; attempt < 10; ++attempt) {
      const double w = rng.range(0.03, 0.2), h = rng.range(0.03, 0.25);
      if (w * h > area_max) continue;
      const double x = rng.range(0.0, 1.0 - w), y = rng.range(0.05, 0.95 - h);
      const Box b{x, y, x + w, y + h};
      if (!free_place(b, 0.6 * std::min(t.height, 1.0))) continue;
      drawObject(img, rng, b.x0, b.y0, b.x1, b.y1, linear(paint_override_ ? paint_ : rng.pick(m.paints)));
      taken.push_back(b);
      set(kCondYellowDistractor);
      break;
    }
  }
  if (present && rng.chance(0.08)) {
    Cylinder s = t;
    // Farther, and smaller than the target's visible part (so the target is the largest yellow object).
    s.height = std::min(t.height * rng.range(0.35, 0.6), std::sqrt(0.5 * visible_area / 0.6));
    s.width = 0.6 * s.height;
    s.bottom = std::max(horizon + 0.03, 0.45 + 0.5 * s.height + rng.range(-0.03, 0.03));
    for (int attempt = 0; attempt < 10 && s.height >= 0.05; ++attempt) {
      s.cx = rng.range(s.width / 2, 1.0 - s.width / 2);
      if (!free_place(boxOf(s), 0.6 * std::min(t.height, 1.0))) continue;
      Light l2 = light;
      l2.highlight = false;
      drawCylinder(img, nullptr, s, paint, l2);
      taken.push_back(boxOf(s));
      set(kCondSecondTarget);
      break;
    }
  }

  cv::Mat mask2(H2, W2, CV_8U, cv::Scalar(0));
  if (present) {
    drawCylinder(img, &mask2, t, paint, light);
    if (light.highlight) set(kCondHighlight);
    // Occluders in front of it.
    if (rng.chance(0.15)) {  // a horizontal band across its middle, reaching beyond its sides
      set(kCondBand);
      const double h = std::min(t.height, 1.0);
      const double bh = rng.range(0.06, 0.25) * h;
      const double yc = t.bottom - h * rng.range(0.3, 0.7);
      const double xa = rng.chance(0.3) ? 0.0 : t.cx - t.width / 2 - rng.range(0.05, 0.3);
      const double xb = rng.chance(0.3) ? 1.0 : t.cx + t.width / 2 + rng.range(0.05, 0.3);
      fillRect(img, toPixels(xa, yc - bh / 2, xb, yc + bh / 2, W2, H2),
               linear(rng.pick(m.occluders)) * static_cast<float>(rng.range(0.7, 1.0)));
    }
    // A thin pole in front, inside the target's visible columns (a tenth of its width in view either side).
    const double va = side && side_left ? side_edge : vis0, vb = side && !side_left ? side_edge : vis1;
    const double pw = std::max(1.5 / W, rng.range(0.03, 0.1) * t.width);
    const double pole_lo = std::max(left + 0.2 * t.width, va + 0.1 * t.width);
    const double pole_hi = std::min(right - 0.2 * t.width, vb - 0.1 * t.width) - pw;
    if (rng.chance(0.1) && pole_lo <= pole_hi) {
      set(kCondPole);
      const double px = rng.range(pole_lo, pole_hi);
      fillRect(img, toPixels(px, 0.0, px + pw, std::min(1.0, t.bottom + 0.05), W2, H2),
               linear(rng.pick(m.occluders)) * static_cast<float>(rng.range(0.6, 1.0)));
    }
    if (side) {  // the obstacle hiding it from one side; the truth loses those columns
      set(kCondSideOccluder);
      const double ext = rng.range(0.05, 0.3);
      const double xa = side_left ? left - ext : side_edge;
      const double xb = side_left ? side_edge : right + ext;
      const cv::Rect r = toPixels(xa, std::max(0.0, t.bottom - t.height - 0.1), xb, std::min(1.0, t.bottom + 0.05), W2, H2);
      fillRect(img, r, linear(rng.pick(m.occluders)) * static_cast<float>(rng.range(0.6, 1.0)));
      if (r.area() > 0) mask2(r).setTo(0);
    }
  }

  // --- The camera -------------------------------------------------------------------------------------
  // Optics: lens blur or motion blur (at the drawing scale), then area sampling to the output size.
  if (rng.chance(0.6)) {
    set(kCondBlur);
    f.blur_sigma = rng.range(0.3, 1.5) * scale;
    cv::GaussianBlur(img, img, cv::Size(0, 0), kSuper * f.blur_sigma);
  }
  if (rng.chance(0.15)) {
    set(kCondMotionBlur);
    const int len = std::max(2, static_cast<int>(std::lround(kSuper * rng.range(3.0, 9.0) * scale)));
    const cv::Mat k = cv::Mat::ones(1, len, CV_32F) / static_cast<float>(len);
    cv::filter2D(img, img, -1, k, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  cv::Mat lin;
  cv::resize(img, lin, cv::Size(W, H), 0, 0, cv::INTER_AREA);
  // Sensor: exposure and vignetting, clipping at saturation; then the white balance (channel gains).
  f.exposure = rng.logRange(0.6, 1.4);
  if (std::fabs(std::log(f.exposure)) > std::log(1.15)) set(kCondGain);
  if (rng.chance(0.7)) {
    f.gain_r = rng.logRange(0.85, 1.2);
    f.gain_b = rng.logRange(0.75, 1.25);
  } else {
    f.gain_r = rng.range(0.97, 1.03);
    f.gain_b = rng.range(0.97, 1.03);
  }
  if (std::fabs(f.gain_r - 1.0) > 0.05 || std::fabs(f.gain_b - 1.0) > 0.05) set(kCondColourCast);
  const double vignette = rng.chance(0.5) ? rng.range(0.1, 0.35) : 0.0;
  if (vignette > 0) set(kCondVignette);
  f.noise_sigma = rng.range(1.0, 8.0);
  if (f.noise_sigma >= 3.0) set(kCondNoise);
  cv::Mat noise(H, W, CV_32FC3);
  cv::RNG(rng.engine()()).fill(noise, cv::RNG::NORMAL, 0.0, f.noise_sigma);
  // Gamma 2.2 by table (4096 steps, interpolated).
  static const std::vector<float> gamma = [] {
    std::vector<float> g(4097);
    for (int i = 0; i <= 4096; ++i) g[i] = 255.0f * std::pow(i / 4096.0f, 1.0f / 2.2f);
    return g;
  }();
  auto encode = [](float v) {
    const float x = v * 4096.0f;
    const int i = std::min(4095, static_cast<int>(x));
    return gamma[i] + (x - i) * (gamma[i + 1] - gamma[i]);
  };
  f.image.create(H, W, CV_8UC3);
  const double r2max = 0.25 * (W * W + H * H);
  const float gains[3] = {static_cast<float>(f.gain_b), 1.0f, static_cast<float>(f.gain_r)};
  for (int y = 0; y < H; ++y) {
    const cv::Vec3f* p = lin.ptr<cv::Vec3f>(y);
    const float* nz = noise.ptr<float>(y);
    uint8_t* o = f.image.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      const double dx = x + 0.5 - W / 2.0, dy = y + 0.5 - H / 2.0;
      const float e = static_cast<float>(f.exposure * (1.0 - vignette * (dx * dx + dy * dy) / r2max));
      for (int ch = 0; ch < 3; ++ch) {
        const float sensor = std::min(1.0f, std::max(0.0f, p[x][ch] * e));
        const float balanced = std::min(1.0f, sensor * gains[ch]);
        const float encoded = encode(balanced) + nz[3 * x + ch];
        o[3 * x + ch] = cv::saturate_cast<uint8_t>(encoded);
      }
    }
  }
  if (rng.chance(0.7)) {
    set(kCondJpeg);
    f.jpeg_quality = static_cast<int>(std::lround(rng.range(35.0, 95.0)));
    std::vector<uchar> bytes;
    cv::imencode(".jpg", f.image, bytes, {cv::IMWRITE_JPEG_QUALITY, f.jpeg_quality});
    f.image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }

  // --- Ground truth: the silhouette at the output size (at least half of a pixel covered) ------------
  cv::Mat cover;
  mask2.convertTo(cover, CV_32F, 1.0 / 255.0);
  cv::resize(cover, cover, cv::Size(W, H), 0, 0, cv::INTER_AREA);
  f.truth_mask = cover >= 0.5f;
  const cv::Moments mo = cv::moments(f.truth_mask, true);
  CameraLikeTruth& tr = f.truth;
  tr.area = static_cast<int>(std::lround(mo.m00));
  if (tr.area > 0) {
    tr.visible = true;
    tr.cx = mo.m10 / mo.m00;
    tr.cy = mo.m01 / mo.m00;
    tr.bbox = cv::boundingRect(f.truth_mask);
    tr.size_height = tr.bbox.height;
    tr.cx_norm = (tr.cx + 0.5) / W;
    tr.size_measure = static_cast<double>(tr.size_height) / H;
  }
  return f;
}

}  // namespace vision
}  // namespace yamabico_rl
