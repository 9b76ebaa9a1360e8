#include "yamabico_rl/sim/camera_model.h"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace yamabico_rl {
namespace sim {

namespace {

constexpr int kMaxImageSide = 4096;
constexpr int kNoiseTableSize = 1 << 16;  // plus one row of slack, so a row read never wraps
constexpr int kMaxPoints = 5 * CameraModel::kCylinderSides + 16;  // 2n corners + 3n edges, at most

struct V3 {
  double x, y, z;
};
struct P2 {
  double u, v;
};

inline bool finite(double a) { return std::isfinite(a); }

// A vertical prism standing on the floor: convex footprint corners (counter-clockwise or not), height.
struct Prism {
  double fx[CameraModel::kCylinderSides], fy[CameraModel::kCylinderSides];
  int n = 0;
  double height = 0;
  // Footprint for the ordering test: a circle (centre, radius) or the polygon above.
  bool circle = false;
  double cx = 0, cy = 0, r = 0;
};

// Thread-local scratch of the rasteriser: the x extent of a polygon on each image row.
struct RowSpans {
  std::vector<double> xmin, xmax;
};
RowSpans& rowSpans(int height) {
  thread_local RowSpans s;
  if (static_cast<int>(s.xmin.size()) < height) {
    s.xmin.resize(height);
    s.xmax.resize(height);
  }
  return s;
}

// Interval of a footprint along the unit axis (ax, ay).
void footprintInterval(const Prism& p, double ax, double ay, double& lo, double& hi) {
  if (p.circle) {
    const double c = p.cx * ax + p.cy * ay;
    lo = c - p.r;
    hi = c + p.r;
    return;
  }
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (int i = 0; i < p.n; ++i) {
    const double d = p.fx[i] * ax + p.fy[i] * ay;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
}

// True when prism a hides prism b wherever the two overlap in the image, seen from (ex, ey). Uses the
// separating line of the two footprints with the widest gap: a ray from the eye that meets both solids
// crosses that line once, from the eye's side to the other, so the solid on the eye's side is met
// first. Footprints that overlap (not a valid scenario) fall back to the centre distances.
bool hides(const Prism& a, const Prism& b, double ex, double ey) {
  double axes[2 * CameraModel::kCylinderSides + 8][2];
  int n_axes = 0;
  auto add_axis = [&](double x, double y) {
    const double l = std::hypot(x, y);
    if (l > 1e-12) {
      axes[n_axes][0] = x / l;
      axes[n_axes][1] = y / l;
      ++n_axes;
    }
  };
  auto add_edge_normals = [&](const Prism& p) {
    for (int i = 0; i < p.n; ++i) {
      const int j = (i + 1) % p.n;
      add_axis(-(p.fy[j] - p.fy[i]), p.fx[j] - p.fx[i]);
    }
  };
  // Separating-axis candidates: edge normals of polygons; centre-to-corner directions for a circle
  // against a polygon; the centre line for two circles.
  if (a.circle && b.circle) {
    add_axis(b.cx - a.cx, b.cy - a.cy);
  } else {
    const Prism& poly = a.circle ? b : a;
    const Prism& circ = a.circle ? a : b;
    add_edge_normals(poly);
    if (!b.circle && !a.circle) {
      add_edge_normals(b);
    } else {
      for (int i = 0; i < poly.n; ++i) add_axis(poly.fx[i] - circ.cx, poly.fy[i] - circ.cy);
    }
  }
  double best_gap = 0, best_mid = 0, best_ax = 0, best_ay = 0;
  bool a_low = false;
  for (int k = 0; k < n_axes; ++k) {
    double alo, ahi, blo, bhi;
    footprintInterval(a, axes[k][0], axes[k][1], alo, ahi);
    footprintInterval(b, axes[k][0], axes[k][1], blo, bhi);
    if (blo - ahi > best_gap) {
      best_gap = blo - ahi;
      best_mid = 0.5 * (ahi + blo);
      a_low = true;
      best_ax = axes[k][0];
      best_ay = axes[k][1];
    }
    if (alo - bhi > best_gap) {
      best_gap = alo - bhi;
      best_mid = 0.5 * (bhi + alo);
      a_low = false;
      best_ax = axes[k][0];
      best_ay = axes[k][1];
    }
  }
  if (best_gap > 0) {
    const bool eye_low = ex * best_ax + ey * best_ay < best_mid;
    return eye_low == a_low;
  }
  auto centre = [](const Prism& p, double& x, double& y) {
    if (p.circle) {
      x = p.cx;
      y = p.cy;
      return;
    }
    x = y = 0;
    for (int i = 0; i < p.n; ++i) {
      x += p.fx[i] / p.n;
      y += p.fy[i] / p.n;
    }
  };
  double acx, acy, bcx, bcy;
  centre(a, acx, acy);
  centre(b, bcx, bcy);
  return std::hypot(acx - ex, acy - ey) < std::hypot(bcx - ex, bcy - ey);
}

// Andrew's monotone chain; writes the hull of pts (sorted in place) to hull, returns its size.
int convexHull(P2* pts, int n, P2* hull) {
  if (n < 3) {
    std::copy(pts, pts + n, hull);
    return n;
  }
  std::sort(pts, pts + n, [](const P2& a, const P2& b) { return a.u < b.u || (a.u == b.u && a.v < b.v); });
  auto cross = [](const P2& o, const P2& a, const P2& b) {
    return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
  };
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  return k - 1;
}

}  // namespace

// Camera position and axes in the map frame for one robot pose (optical frame: x right, y down, z ahead).
struct CameraModel::Frame {
  V3 eye;
  V3 right, down, ahead;

  V3 toCamera(double x, double y, double z) const {
    const double dx = x - eye.x, dy = y - eye.y, dz = z - eye.z;
    return {dx * right.x + dy * right.y + dz * right.z, dx * down.x + dy * down.y + dz * down.z,
            dx * ahead.x + dy * ahead.y + dz * ahead.z};
  }
};

namespace {

// Everything one render() call needs to draw polygons into the image.
class Painter {
 public:
  Painter(cv::Mat& image, const CameraIntrinsics& k, const uint8_t* color_rows)
      : image_(image), k_(k), color_rows_(color_rows), spans_(rowSpans(k.height)) {}

  P2 project(const V3& p) const { return {k_.cx + k_.fx * p.x / p.z, k_.cy + k_.fy * p.y / p.z}; }

  // Fills a convex polygon given in image coordinates; a pixel is painted when its centre is inside.
  void fillConvex(const P2* poly, int n, int color) {
    if (n < 3) return;
    const int w = k_.width;
    double vmin = poly[0].v, vmax = poly[0].v;
    for (int i = 1; i < n; ++i) {
      vmin = std::min(vmin, poly[i].v);
      vmax = std::max(vmax, poly[i].v);
    }
    const int r0 = rowIndex(vmin), r1 = rowIndex(vmax);  // rows r0 .. r1-1 have their centres inside
    if (r1 <= r0) return;
    double* xmin = spans_.xmin.data();
    double* xmax = spans_.xmax.data();
    for (int r = r0; r < r1; ++r) {
      xmin[r] = std::numeric_limits<double>::infinity();
      xmax[r] = -std::numeric_limits<double>::infinity();
    }
    for (int i = 0; i < n; ++i) {
      P2 a = poly[i], b = poly[(i + 1) % n];
      if (a.v == b.v) continue;
      if (a.v > b.v) std::swap(a, b);
      const int ea = rowIndex(a.v), eb = rowIndex(b.v);
      const double slope = (b.u - a.u) / (b.v - a.v);
      for (int r = ea; r < eb; ++r) {
        const double x = a.u + (r + 0.5 - a.v) * slope;
        xmin[r] = std::min(xmin[r], x);
        xmax[r] = std::max(xmax[r], x);
      }
    }
    const uint8_t* src = color_rows_ + static_cast<size_t>(color) * 3 * w;
    for (int r = r0; r < r1; ++r) {
      if (!(xmax[r] > xmin[r])) continue;
      const int c0 = colIndex(xmin[r]), c1 = colIndex(xmax[r]);
      if (c1 > c0) std::memcpy(image_.ptr<uint8_t>(r) + 3 * c0, src + 3 * c0, 3 * static_cast<size_t>(c1 - c0));
    }
  }

  // Clips a convex polygon (camera frame) against the near plane, projects and fills it.
  void fillFace(const V3* in, int n, int color) {
    V3 clipped[kMaxPoints];
    int m = 0;
    for (int i = 0; i < n && m < kMaxPoints - 1; ++i) {
      const V3& a = in[i];
      const V3& b = in[(i + 1) % n];
      const bool ia = a.z > CameraModel::kNearClip, ib = b.z > CameraModel::kNearClip;
      if (ia) clipped[m++] = a;
      if (ia != ib) clipped[m++] = nearPoint(a, b);
    }
    P2 pts[kMaxPoints];
    for (int i = 0; i < m; ++i) pts[i] = project(clipped[i]);
    fillConvex(pts, m, color);
  }

  // Draws a prism given its footprint corners in the camera frame at floor level and the height offset
  // (the camera-frame vector of a vertical step of the prism's height).
  void fillPrism(const V3* bottom, int n, const V3& up, int color, int top_color, bool top_visible) {
    V3 top[CameraModel::kCylinderSides];
    for (int i = 0; i < n; ++i) top[i] = {bottom[i].x + up.x, bottom[i].y + up.y, bottom[i].z + up.z};
    P2 pts[kMaxPoints];
    int m = 0;
    auto keep = [&](const V3& p) { pts[m++] = project(p); };
    auto edge = [&](const V3& a, const V3& b) {
      if ((a.z > CameraModel::kNearClip) != (b.z > CameraModel::kNearClip)) keep(nearPoint(a, b));
    };
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      if (bottom[i].z > CameraModel::kNearClip) keep(bottom[i]);
      if (top[i].z > CameraModel::kNearClip) keep(top[i]);
      edge(bottom[i], bottom[j]);
      edge(top[i], top[j]);
      edge(bottom[i], top[i]);
    }
    P2 hull[kMaxPoints + 1];
    const int hn = convexHull(pts, m, hull);
    fillConvex(hull, hn, color);
    if (top_visible) fillFace(top, n, top_color);
  }

 private:
  static V3 nearPoint(const V3& a, const V3& b) {
    const double t = (CameraModel::kNearClip - a.z) / (b.z - a.z);
    return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), CameraModel::kNearClip};
  }
  // First row (or column) whose centre is at or after coordinate c, clamped to the image.
  int rowIndex(double c) const { return clampIndex(c, k_.height); }
  int colIndex(double c) const { return clampIndex(c, k_.width); }
  static int clampIndex(double c, int n) {
    const double i = std::ceil(c - 0.5);
    if (!(i > 0)) return 0;  // also NaN
    return i >= n ? n : static_cast<int>(i);
  }

  cv::Mat& image_;
  const CameraIntrinsics& k_;
  const uint8_t* color_rows_;
  RowSpans& spans_;
};

}  // namespace

CameraModel::CameraModel(const CameraConfig& camera, const FieldConfig& field, SceneColors colors)
    : camera_(camera), field_(field), colors_(colors) {
  if (camera.width < 1 || camera.width > kMaxImageSide || camera.height < 1 || camera.height > kMaxImageSide) {
    throw std::invalid_argument("CameraModel: image size " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height) + " is outside 1..4096");
  }
  if (!(camera.hfov_deg > 0 && camera.hfov_deg < 180)) {
    throw std::invalid_argument("CameraModel: camera/hfov_deg " + std::to_string(camera.hfov_deg) +
                                " is outside (0, 180)");
  }
  if (!(camera.tilt_deg > -90 && camera.tilt_deg < 90)) {
    throw std::invalid_argument("CameraModel: camera/tilt_deg " + std::to_string(camera.tilt_deg) +
                                " is outside (-90, 90)");
  }
  if (!finite(camera.mount_height) || !finite(camera.mount_x) || !(camera.noise_stddev >= 0) ||
      !finite(camera.noise_stddev)) {
    throw std::invalid_argument("CameraModel: camera/mount_height, mount_x and noise_stddev must be finite, "
                                "noise_stddev >= 0");
  }
  const double sizes[] = {field.size, field.wall_height, field.target_diameter, field.target_height,
                          field.obstacle_height};
  for (double s : sizes) {
    if (!(s > 0) || !finite(s)) {
      throw std::invalid_argument("CameraModel: field sizes must be positive and finite");
    }
  }

  intrinsics_.width = camera.width;
  intrinsics_.height = camera.height;
  intrinsics_.fx = 0.5 * camera.width / std::tan(0.5 * deg2rad(camera.hfov_deg));
  intrinsics_.fy = intrinsics_.fx;
  intrinsics_.cx = 0.5 * camera.width;
  intrinsics_.cy = 0.5 * camera.height;
  sin_tilt_ = std::sin(deg2rad(camera.tilt_deg));
  cos_tilt_ = std::cos(deg2rad(camera.tilt_deg));

  // A regular polygon with the cylinder's area: the silhouette error is below 0.3 % of the radius.
  const double step = 2.0 * M_PI / kCylinderSides;
  for (int i = 0; i < kCylinderSides; ++i) {
    cyl_cos_[i] = std::cos(i * step);
    cyl_sin_[i] = std::sin(i * step);
  }
  cyl_scale_ = std::sqrt(step / std::sin(step));

  const cv::Vec3b palette[kColorCount] = {colors.sky,    colors.floor,      colors.wall,
                                          colors.wall_side, colors.wall_top, colors.target,
                                          colors.target_top, colors.obstacle, colors.obstacle_top};
  color_rows_.resize(static_cast<size_t>(kColorCount) * 3 * camera.width);
  for (int c = 0; c < kColorCount; ++c) {
    for (int i = 0; i < camera.width; ++i) {
      for (int ch = 0; ch < 3; ++ch) color_rows_[(static_cast<size_t>(c) * camera.width + i) * 3 + ch] = palette[c][ch];
    }
  }

  if (camera.noise_stddev > 0) {
    // The table is fixed (its own seed); the frames' randomness comes from the caller's generator.
    std::mt19937_64 table_rng(0x9e3779b97f4a7c15ULL);
    std::normal_distribution<double> normal(0.0, camera.noise_stddev);
    // Stored as the positive and negative parts: a pixel gets sat(sat(p + pos) - neg) = clamp(p + n),
    // two saturating byte operations that vectorise.
    const size_t n = kNoiseTableSize + 3 * static_cast<size_t>(camera.width);
    noise_pos_.resize(n);
    noise_neg_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const double v = std::max(-255.0, std::min(255.0, std::round(normal(table_rng))));
      noise_pos_[i] = static_cast<uint8_t>(v > 0 ? v : 0);
      noise_neg_[i] = static_cast<uint8_t>(v < 0 ? -v : 0);
    }
  }
}

CameraModel::Frame CameraModel::frameFor(const Pose2D& robot) const {
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  Frame f;
  f.eye = {robot.x + camera_.mount_x * c, robot.y + camera_.mount_x * s, camera_.mount_height};
  f.ahead = {c * cos_tilt_, s * cos_tilt_, -sin_tilt_};
  f.right = {s, -c, 0.0};
  f.down = {-c * sin_tilt_, -s * sin_tilt_, -cos_tilt_};
  return f;
}

Pose2D CameraModel::cameraPose(const Pose2D& robot) const {
  const Frame f = frameFor(robot);
  return {f.eye.x, f.eye.y, robot.theta};
}

Projection CameraModel::project(const Pose2D& robot, double x, double y, double z) const {
  const V3 p = frameFor(robot).toCamera(x, y, z);
  Projection out;
  out.depth = p.z;
  out.in_front = p.z > 0;
  if (out.in_front) {
    out.u = intrinsics_.cx + intrinsics_.fx * p.x / p.z;
    out.v = intrinsics_.cy + intrinsics_.fy * p.y / p.z;
  }
  return out;
}

void CameraModel::render(const Scenario& scene, const Pose2D& robot, cv::Mat& image, std::mt19937_64* noise) const {
  if (!finite(robot.x) || !finite(robot.y) || !finite(robot.theta)) {
    throw std::invalid_argument("CameraModel::render: non-finite robot pose");
  }
  const Obstacle& ob = scene.obstacle;
  if (!finite(scene.target_x) || !finite(scene.target_y) || !finite(ob.x) || !finite(ob.y) || !finite(ob.theta) ||
      !finite(ob.width) || !finite(ob.height)) {
    throw std::invalid_argument("CameraModel::render: non-finite number in the scenario");
  }
  const int w = camera_.width, h = camera_.height;
  image.create(h, w, CV_8UC3);
  const Frame f = frameFor(robot);
  const uint8_t* rows = color_rows_.data();
  Painter painter(image, intrinsics_, rows);

  // Background: sky above the horizon, floor below (no roll: the horizon is the row v = cy - fy tan(tilt)).
  const double horizon = intrinsics_.cy - intrinsics_.fy * sin_tilt_ / cos_tilt_;
  for (int r = 0; r < h; ++r) {
    const int c = r + 0.5 > horizon ? kFloor : kSky;
    std::memcpy(image.ptr<uint8_t>(r), rows + static_cast<size_t>(c) * 3 * w, 3 * static_cast<size_t>(w));
  }

  // Inner wall faces, counter-clockwise around the field; the walls along x (y = 0, y = size) face +-y.
  const double s = field_.size, wh = field_.wall_height;
  const double cx[4] = {0, s, s, 0}, cy[4] = {0, 0, s, s};
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const V3 quad[4] = {f.toCamera(cx[i], cy[i], 0), f.toCamera(cx[j], cy[j], 0), f.toCamera(cx[j], cy[j], wh),
                        f.toCamera(cx[i], cy[i], wh)};
    painter.fillFace(quad, 4, i % 2 == 0 ? kWall : kWallSide);
  }
  if (f.eye.z > wh) {
    const double t = field_.wall_thickness;
    const double ox[4] = {-t, s + t, s + t, -t}, oy[4] = {-t, -t, s + t, s + t};
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      const V3 quad[4] = {f.toCamera(cx[i], cy[i], wh), f.toCamera(ox[i], oy[i], wh), f.toCamera(ox[j], oy[j], wh),
                          f.toCamera(cx[j], cy[j], wh)};
      painter.fillFace(quad, 4, kWallTop);
    }
  }

  // Target and obstacle as prisms (footprints in the map frame).
  auto make_cylinder = [&](Prism& p, double x, double y, double diameter, double height) {
    p.n = kCylinderSides;
    p.height = height;
    p.circle = true;
    p.cx = x;
    p.cy = y;
    p.r = 0.5 * diameter * cyl_scale_;  // the corner radius: encloses the drawn polygon
    for (int i = 0; i < kCylinderSides; ++i) {
      p.fx[i] = x + p.r * cyl_cos_[i];
      p.fy[i] = y + p.r * cyl_sin_[i];
    }
  };
  Prism target;
  make_cylinder(target, scene.target_x, scene.target_y, field_.target_diameter, field_.target_height);
  Prism obstacle;
  bool has_obstacle = false;
  if (ob.shape == Obstacle::Shape::Cylinder && ob.width > 0) {
    make_cylinder(obstacle, ob.x, ob.y, ob.width, field_.obstacle_height);
    has_obstacle = true;
  } else if (ob.shape == Obstacle::Shape::Box && ob.width > 0 && ob.height > 0) {
    const auto corners = boxCorners(ob);
    obstacle.n = 4;
    obstacle.height = field_.obstacle_height;
    for (int i = 0; i < 4; ++i) {
      obstacle.fx[i] = corners[i][0];
      obstacle.fy[i] = corners[i][1];
    }
    has_obstacle = true;
  }

  auto draw = [&](const Prism& p, int color, int top_color) {
    V3 bottom[kCylinderSides];
    for (int i = 0; i < p.n; ++i) bottom[i] = f.toCamera(p.fx[i], p.fy[i], 0);
    const V3 up = {f.right.z * p.height, f.down.z * p.height, f.ahead.z * p.height};
    painter.fillPrism(bottom, p.n, up, color, top_color, f.eye.z > p.height);
  };
  if (!has_obstacle) {
    draw(target, kTarget, kTargetTop);
  } else if (hides(target, obstacle, f.eye.x, f.eye.y)) {
    draw(obstacle, kObstacle, kObstacleTop);
    draw(target, kTarget, kTargetTop);
  } else {
    draw(target, kTarget, kTargetTop);
    draw(obstacle, kObstacle, kObstacleTop);
  }

  if (noise && !noise_pos_.empty()) addNoise(image, *noise);
}

void CameraModel::addNoise(cv::Mat& image, std::mt19937_64& rng) const {
  // One draw from the caller's generator seeds a xorshift that picks each row's table offset.
  uint64_t x = rng() | 1;
  const int n = 3 * camera_.width;
  for (int r = 0; r < image.rows; ++r) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const size_t offset = x >> 48;  // 0 .. kNoiseTableSize - 1
    const uint8_t* pos = noise_pos_.data() + offset;
    const uint8_t* neg = noise_neg_.data() + offset;
    uint8_t* px = image.ptr<uint8_t>(r);
    int i = 0;
#if CV_SIMD128
    for (; i + 16 <= n; i += 16) {
      const cv::v_uint8x16 v = (cv::v_load(px + i) + cv::v_load(pos + i)) - cv::v_load(neg + i);  // saturating
      cv::v_store(px + i, v);
    }
#endif
    for (; i < n; ++i) {
      const int v = px[i] + pos[i] - neg[i];
      px[i] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
  }
}

}  // namespace sim
}  // namespace yamabico_rl
