#include "yamabico_rl/sonar/synthetic_exploration.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace yamabico_rl {
namespace sonar {

namespace {

struct Vec {
  double x = 0.0, y = 0.0;
};
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y}; }
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
Vec operator*(double s, Vec a) { return {s * a.x, s * a.y}; }
double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y; }
double cross(Vec a, Vec b) { return a.x * b.y - a.y * b.x; }
double norm(Vec a) { return std::sqrt(dot(a, a)); }

struct Segment {
  Vec a, b;
};
struct Circle {
  Vec c;
  double r;
};

struct World {
  std::vector<Segment> segments;
  std::vector<Circle> circles;

  // Distance along the ray to the first surface that echoes back, or a negative number.
  double cast(Vec o, Vec u, double cos_min) const {
    // A ray reflected away by the nearest surface hears nothing, even if something lies behind.
    double nearest = 1e300;
    double nearest_cos = 0.0;
    for (const Segment& s : segments) {
      const Vec e = s.b - s.a;
      const double den = cross(u, e);
      if (std::abs(den) < 1e-12) continue;
      const Vec w = s.a - o;
      const double t = cross(w, e) / den;
      const double q = cross(w, u) / den;
      if (t < 0.0 || q < 0.0 || q > 1.0) continue;
      if (t < nearest) {
        nearest = t;
        nearest_cos = std::abs(cross(u, e)) / norm(e);
      }
    }
    for (const Circle& c : circles) {
      const Vec w = o - c.c;
      const double b = dot(w, u);
      const double cc = dot(w, w) - c.r * c.r;
      const double disc = b * b - cc;
      if (disc < 0.0) continue;
      double t = -b - std::sqrt(disc);
      if (t < 0.0) t = cc <= 0.0 ? 0.0 : -b + std::sqrt(disc);
      if (t < 0.0) continue;
      if (t < nearest) {
        nearest = t;
        const Vec hit = o + t * u;
        const Vec n = (1.0 / std::max(norm(hit - c.c), 1e-12)) * (hit - c.c);
        nearest_cos = std::abs(dot(u, n));
      }
    }
    if (nearest == 1e300) return -1.0;
    if (nearest <= 1e-9) return 0.0;  // the transducer touches a surface
    return nearest_cos >= cos_min ? nearest : -1.0;
  }

  bool collides(Vec p, double r) const {
    for (const Segment& s : segments) {
      const Vec e = s.b - s.a;
      const double q = std::clamp(dot(p - s.a, e) / dot(e, e), 0.0, 1.0);
      if (norm(p - (s.a + q * e)) < r) return true;
    }
    for (const Circle& c : circles)
      if (norm(p - c.c) < r + c.r) return true;
    return false;
  }
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(g_() >> 11) * 0x1.0p-53); }
  int integer(int lo, int hi) { return lo + static_cast<int>(g_() % static_cast<std::uint64_t>(hi - lo + 1)); }
  double gauss() {  // Box-Muller: the same numbers on every standard library
    const double u1 = std::max(uniform(0.0, 1.0), 1e-300), u2 = uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 g_;
};

World makeLayout(const SyntheticExplorationConfig& cfg, Rng& rng) {
  World w;
  const double f = cfg.field;
  w.segments = {{{0, 0}, {f, 0}}, {{f, 0}, {f, f}}, {{f, f}, {0, f}}, {{0, f}, {0, 0}}};
  const Circle target{{rng.uniform(0.4, f - 0.4), rng.uniform(0.4, f - 0.4)}, 0.20};
  w.circles.push_back(target);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const Vec c{rng.uniform(0.5, f - 0.5), rng.uniform(0.5, f - 0.5)};
    const double size = rng.uniform(0.20, 0.50);
    if (norm(c - target.c) < target.r + size + 0.3) continue;
    if (rng.uniform(0.0, 1.0) < 0.5) {
      w.circles.push_back({c, size / 2.0});
    } else {
      const double h = rng.uniform(0.20, 0.50);
      const double th = rng.uniform(-M_PI, M_PI);
      const Vec ex{std::cos(th) * size / 2.0, std::sin(th) * size / 2.0};
      const Vec ey{-std::sin(th) * h / 2.0, std::cos(th) * h / 2.0};
      const Vec p0 = c - ex - ey, p1 = c + ex - ey, p2 = c + ex + ey, p3 = c - ex + ey;
      w.segments.push_back({p0, p1});
      w.segments.push_back({p1, p2});
      w.segments.push_back({p2, p3});
      w.segments.push_back({p3, p0});
    }
    break;
  }
  return w;
}

}  // namespace

SampleMatrix syntheticExploration(std::uint64_t steps, std::uint64_t seed, const SyntheticExplorationConfig& cfg) {
  Rng rng(seed);
  SampleMatrix out(static_cast<Eigen::Index>(steps), kFrontSonars);
  const double cos_min = std::cos(cfg.max_incidence_deg * M_PI / 180.0);
  const double half_fov = cfg.fov_deg * M_PI / 360.0;
  World world;
  double x = 0, y = 0, th = 0;
  int left = 0, right = 0, hold = 0;
  for (std::uint64_t step = 0; step < steps; ++step) {
    if (step % static_cast<std::uint64_t>(std::max(1, cfg.steps_per_layout)) == 0) {
      world = makeLayout(cfg, rng);
      for (int attempt = 0; attempt < 1000; ++attempt) {
        x = rng.uniform(cfg.robot_radius, cfg.field - cfg.robot_radius);
        y = rng.uniform(cfg.robot_radius, cfg.field - cfg.robot_radius);
        th = rng.uniform(-M_PI, M_PI);
        if (!world.collides({x, y}, cfg.robot_radius + 0.02)) break;
      }
    }
    // The readings of this step.
    for (int i = 0; i < kFrontSonars; ++i) {
      const double a = th + (-90.0 + 30.0 * i) * M_PI / 180.0;
      const Vec o{x + cfg.ring_radius * std::cos(a), y + cfg.ring_radius * std::sin(a)};
      double best = cfg.max_range;
      for (int k = 0; k < cfg.rays; ++k) {
        const double ra = cfg.rays > 1 ? a - half_fov + 2.0 * half_fov * k / (cfg.rays - 1) : a;
        const double t = world.cast(o, {std::cos(ra), std::sin(ra)}, cos_min);
        if (t >= 0.0) best = std::min(best, t);
      }
      if (cfg.noise_stddev > 0.0) best = std::clamp(best + cfg.noise_stddev * rng.gauss(), 0.0, cfg.max_range);
      out(static_cast<Eigen::Index>(step), i) = best;
    }
    // Then move: a random wheel command held for a random number of steps; a blocked move is not made.
    if (hold-- <= 0) {
      left = rng.integer(-1, 1);
      right = rng.integer(-1, 1);
      hold = rng.integer(1, 10);
    }
    const double vl = left * cfg.wheel_speed, vr = right * cfg.wheel_speed;
    const double v = 0.5 * (vl + vr), w = (vr - vl) / cfg.wheel_track;
    constexpr int kSub = 4;
    const double dt = cfg.control_period / kSub;
    for (int s = 0; s < kSub; ++s) {
      const double nth = th + w * dt;
      const double nx = x + v * dt * std::cos(th + 0.5 * w * dt), ny = y + v * dt * std::sin(th + 0.5 * w * dt);
      if (world.collides({nx, ny}, cfg.robot_radius)) {
        hold = 0;
        break;
      }
      x = nx;
      y = ny;
      th = nth;
    }
  }
  return out;
}

}  // namespace sonar
}  // namespace yamabico_rl
