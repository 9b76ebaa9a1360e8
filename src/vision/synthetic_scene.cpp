#include "yamabico_rl/vision/synthetic_scene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace yamabico_rl {
namespace vision {

namespace {
cv::Rect toPixels(const cv::Rect2d& r, int width, int height) {
  const int x0 = static_cast<int>(std::lround(r.x * width));
  const int y0 = static_cast<int>(std::lround(r.y * height));
  const int x1 = static_cast<int>(std::lround((r.x + r.width) * width));
  const int y1 = static_cast<int>(std::lround((r.y + r.height) * height));
  return cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, width, height);
}

cv::Scalar scalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

// The cylinder's silhouette, column by column: its top and bottom rims are arcs (highest / lowest
// in the middle, where the rim is nearest the camera).
void drawTarget(const SyntheticScene& s, int width, int height, cv::Mat& image, cv::Mat* mask) {
  const double w = s.target_width * width;
  const double cx = s.target_cx * width;
  const double bottom = s.target_bottom * height;  // lowest row (pixel index) of the silhouette
  const double top = bottom - s.target_height * height + 1.0;
  const double curve = s.target_curve * w;
  const int x0 = std::max(0, static_cast<int>(std::ceil(cx - w / 2)));
  const int x1 = std::min(width - 1, static_cast<int>(std::floor(cx + w / 2 - 1e-9)));
  for (int x = x0; x <= x1; ++x) {
    const double t = std::min(1.0, std::fabs((x + 0.5 - cx) / (w / 2)));
    const double sag = curve * (1.0 - std::sqrt(1.0 - t * t));
    const int ya = std::max(0, static_cast<int>(std::lround(top + sag)));
    const int yb = std::min(height - 1, static_cast<int>(std::lround(bottom - sag)));
    for (int y = ya; y <= yb; ++y) {
      image.at<cv::Vec3b>(y, x) = s.target;
      if (mask) mask->at<uint8_t>(y, x) = 255;
    }
  }
}
}  // namespace

void renderSyntheticScene(const SyntheticScene& s, int width, int height, cv::Mat& image, std::mt19937_64* noise_rng,
                          cv::Mat* target_mask) {
  image.create(height, width, CV_8UC3);
  const int horizon = std::clamp(static_cast<int>(std::lround(s.horizon * height)), 0, height);
  image.rowRange(0, horizon).setTo(scalar(s.wall));
  image.rowRange(horizon, height).setTo(scalar(s.floor));
  if (target_mask) {
    target_mask->create(height, width, CV_8U);
    target_mask->setTo(0);
  }
  for (const auto& p : s.patches) {
    if (!p.in_front) image(toPixels(p.rect, width, height)).setTo(scalar(p.bgr));
  }
  if (s.target_present) drawTarget(s, width, height, image, target_mask);
  for (const auto& p : s.patches) {
    if (!p.in_front) continue;
    const cv::Rect r = toPixels(p.rect, width, height);
    image(r).setTo(scalar(p.bgr));
    if (target_mask) (*target_mask)(r).setTo(0);
  }
  if (s.brightness != 1.0) image.convertTo(image, CV_8UC3, s.brightness);
  if (s.noise_stddev > 0 && noise_rng) {
    std::normal_distribution<double> n(0.0, s.noise_stddev);
    for (int y = 0; y < height; ++y) {
      uint8_t* p = image.ptr<uint8_t>(y);
      for (int i = 0; i < 3 * width; ++i) p[i] = cv::saturate_cast<uint8_t>(p[i] + n(*noise_rng));
    }
  }
}

SyntheticScene randomSyntheticScene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SyntheticScene s;
  s.horizon = 0.25 + 0.2 * u(rng);
  s.target_present = u(rng) < 0.9;
  // Apparent height from far (0.1) to very near (1.3, cut by the image); width follows the cylinder's
  // 0.4 x 0.5 m proportions in a 4:3 image.
  const double height = 0.1 + 1.2 * u(rng) * u(rng);
  s.target_height = height;
  s.target_width = height * 0.8 * 0.75;
  s.target_cx = -0.1 + 1.2 * u(rng);
  s.target_bottom = std::max(s.horizon + 0.05, 0.45 + 0.5 * height + 0.1 * (u(rng) - 0.5));
  if (u(rng) < 0.5) {
    // An obstacle standing in front, cutting the target on one side (or hiding it).
    SyntheticPatch o;
    o.bgr = s.obstacle;
    const double ow = 0.1 + 0.4 * u(rng);
    const double ox = s.target_cx - s.target_width / 2 - ow + (s.target_width + ow) * u(rng);
    const double oh = std::max(0.1, s.target_height * (1.0 + 0.5 * u(rng)));
    const double obottom = std::min(1.0, s.target_bottom + 0.2 * u(rng));
    o.rect = cv::Rect2d(ox, obottom - oh, ow, oh);
    s.patches.push_back(o);
  }
  if (u(rng) < 0.25) {
    const cv::Vec3b options[] = {colours::kOrange, colours::kGreen, colours::kWhite, colours::kRed,
                                 colours::kPaleYellow};
    SyntheticPatch d;
    d.bgr = options[std::uniform_int_distribution<int>(0, 4)(rng)];
    d.in_front = false;
    d.rect = cv::Rect2d(u(rng) * 0.9, s.horizon - 0.1 + 0.3 * u(rng), 0.05 + 0.1 * u(rng), 0.05 + 0.2 * u(rng));
    s.patches.push_back(d);
  }
  return s;
}

}  // namespace vision
}  // namespace yamabico_rl
