// yamabico_bench_vision_accuracy: the tracker on simulator images against ground truth from the
// simulator's geometry, over random scenarios.
//
//   yamabico bench vision_accuracy [--scenarios N] [--seed S] [--noise SIGMA] [--width W --height H]
//                                  [--config SIM_YAML] [--tracker TRACKER_YAML] [--show K]
//                                  [--detections FILE] [--compare FILE]
//
// Each scenario comes from the simulator's seeded generator: even ones as generated (random heading,
// so the target is often out of view), odd ones with the robot facing the target (within 0.5 rad) at
// a random distance of 0.5 .. 3 m. The camera image is rendered by sim::CameraModel; the truth is
// the target cylinder's outline (720 points on each rim) projected with CameraModel::project():
//  - fully in view: every outline point in front of the camera and inside the image, and no part of
//    the obstacle in front of the target within the bearings the target covers (seen from the camera);
//  - the true state: position from the silhouette's area centroid u / width, size from its height
//    (v_max - v_min) / height, cut by the same thresholds as the tracker's.
// Agreement is counted on the fully-in-view frames; every disagreement is listed with its cause:
// "threshold" when the true value lies within 1.5 px of the threshold it fell on the other side of
// (pixel discretisation of the rendering), else "other". Frames with the target wholly out of view
// or wholly behind the obstacle count the tracker's false detections. --detections FILE writes the
// tracker's detection of every scenario (JSON lines); --compare FILE counts the scenarios whose
// detection or state differs from such a file (written by another build or config), to show whether a
// change of the tracker alters its output on the simulator's frames. Progress on stderr; the last line
// of stdout is the JSON.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/sim/camera_model.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using nlohmann::json;

static const char* kUsage =
    "usage: yamabico bench vision_accuracy [--scenarios N] [--seed S] [--noise SIGMA] [--width W --height H]\n"
    "                                      [--config SIM_YAML] [--tracker TRACKER_YAML] [--show K]\n"
    "                                      [--detections FILE] [--compare FILE] [--config-dir DIR] [--profile P]\n"
    "  --scenarios N  random scenarios (default 10000)\n"
    "  --seed S       seed of the scenario generator (default 1)\n"
    "  --noise SIGMA  camera pixel noise (default: the sim config's camera/noise_stddev)\n"
    "  --width/--height  camera resolution (default: the sim config's)\n"
    "  --show K       list at most K disagreements (default 20)\n"
    "  --detections FILE  write the tracker's detection of each scenario (JSON lines)\n"
    "  --compare FILE     count the scenarios whose detection differs from FILE's (same scenarios)\n"
    YAMABICO_CONFIG_SET_USAGE;

namespace {

struct P2 {
  double u, v;
};

// Convex hull (monotone chain), counter-clockwise in (u, v).
std::vector<P2> hull(std::vector<P2> p) {
  std::sort(p.begin(), p.end(), [](const P2& a, const P2& b) { return a.u < b.u || (a.u == b.u && a.v < b.v); });
  if (p.size() < 3) return p;
  auto cross = [](const P2& o, const P2& a, const P2& b) {
    return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
  };
  std::vector<P2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

struct Truth {
  // FullyInView: wholly inside the image and not occluded; Partly: cut by the image border, partly
  // occluded, or partly behind the camera; Hidden: wholly behind the obstacle; OutOfView: its
  // silhouette does not meet the image.
  enum Kind { FullyInView, Partly, Hidden, OutOfView } kind = OutOfView;
  double x_norm = 0, size = 0;  // fully in view only
  bool occluded = false;
};

const char* kindName(Truth::Kind k) {
  switch (k) {
    case Truth::FullyInView: return "fully_in_view";
    case Truth::Partly: return "partly";
    case Truth::Hidden: return "hidden";
    case Truth::OutOfView: return "out_of_view";
  }
  return "?";
}

// Bearing interval [lo, hi] (relative to `ref`, wrapped) that a footprint covers seen from (ex, ey).
void bearingInterval(const std::vector<std::pair<double, double>>& pts, double ex, double ey, double ref, double& lo,
                     double& hi) {
  lo = 1e9;
  hi = -1e9;
  for (const auto& [x, y] : pts) {
    const double a = sim::wrapAngle(std::atan2(y - ey, x - ex) - ref);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
}

// Distance from (ex, ey) along bearing `a` to a convex footprint given by its outline points (a
// dense polygon), or infinity.
double rayDistance(const std::vector<std::pair<double, double>>& poly, double ex, double ey, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = INFINITY;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& [x1, y1] = poly[i];
    const auto& [x2, y2] = poly[(i + 1) % poly.size()];
    const double ex_ = x2 - x1, ey_ = y2 - y1;
    const double den = dx * ey_ - dy * ex_;
    if (std::fabs(den) < 1e-12) continue;
    const double t = ((x1 - ex) * ey_ - (y1 - ey) * ex_) / den;
    const double s = ((x1 - ex) * dy - (y1 - ey) * dx) / den;
    if (t > 0 && s >= 0 && s <= 1) best = std::min(best, t);
  }
  return best;
}

Truth truthFor(const sim::CameraModel& cam, const sim::SimConfig& cfg, const sim::Scenario& sc) {
  const sim::Pose2D& robot = sc.robot;
  const int w = cam.intrinsics().width, h = cam.intrinsics().height;
  const double r = 0.5 * cfg.field.target_diameter, ht = cfg.field.target_height;
  constexpr int kPoints = 720;
  std::vector<P2> pts;
  std::vector<std::pair<double, double>> target_outline;
  bool all_front = true, all_inside = true, any_inside = false;
  for (int i = 0; i < kPoints; ++i) {
    const double a = 2 * M_PI * i / kPoints;
    const double x = sc.target_x + r * std::cos(a), y = sc.target_y + r * std::sin(a);
    target_outline.push_back({x, y});
    for (double z : {0.0, ht}) {
      const sim::Projection p = cam.project(robot, x, y, z);
      if (!p.in_front) {
        all_front = false;
        continue;
      }
      const bool inside = p.u >= 0 && p.u <= w && p.v >= 0 && p.v <= h;
      all_inside = all_inside && inside;
      any_inside = any_inside || inside;
      pts.push_back({p.u, p.v});
    }
  }
  // The silhouette may meet the image without an outline point inside it (seen from very near, or
  // across a corner): intersect the projected hull with the image rectangle.
  const std::vector<P2> poly = hull(pts);
  if (!any_inside && all_front && poly.size() >= 3) {
    std::vector<cv::Point2f> a, b, inter;
    for (const P2& p : poly) a.emplace_back(static_cast<float>(p.u), static_cast<float>(p.v));
    const float fw = static_cast<float>(w), fh = static_cast<float>(h);
    b = {{0.f, 0.f}, {fw, 0.f}, {fw, fh}, {0.f, fh}};
    any_inside = cv::intersectConvexConvex(a, b, inter, true) > 0.0f;
  }

  Truth t;
  bool hidden = false;
  // Occlusion: does the obstacle come between the camera and the target at some bearing?
  const sim::Pose2D eye = cam.cameraPose(robot);
  const sim::Obstacle& ob = sc.obstacle;
  if (ob.shape != sim::Obstacle::Shape::None && ob.width > 0) {
    std::vector<std::pair<double, double>> obstacle_outline;
    if (ob.shape == sim::Obstacle::Shape::Cylinder) {
      for (int i = 0; i < kPoints; ++i) {
        const double a = 2 * M_PI * i / kPoints;
        obstacle_outline.push_back({ob.x + 0.5 * ob.width * std::cos(a), ob.y + 0.5 * ob.width * std::sin(a)});
      }
    } else {
      const double c = std::cos(ob.theta), s = std::sin(ob.theta), hx = 0.5 * ob.width, hy = 0.5 * ob.height;
      const double lx[4] = {-hx, hx, hx, -hx}, ly[4] = {-hy, -hy, hy, hy};
      for (int i = 0; i < 4; ++i) {
        obstacle_outline.push_back({ob.x + c * lx[i] - s * ly[i], ob.y + s * lx[i] + c * ly[i]});
      }
    }
    const double ref = std::atan2(sc.target_y - eye.y, sc.target_x - eye.x);
    double tlo, thi, olo, ohi;
    bearingInterval(target_outline, eye.x, eye.y, ref, tlo, thi);
    bearingInterval(obstacle_outline, eye.x, eye.y, ref, olo, ohi);
    const double lo = std::max(tlo, olo), hi = std::min(thi, ohi);
    if (lo < hi && ohi - olo < M_PI) {
      const double a = ref + 0.5 * (lo + hi);
      t.occluded = rayDistance(obstacle_outline, eye.x, eye.y, a) < rayDistance(target_outline, eye.x, eye.y, a);
      // Wholly behind it: every bearing of the target is covered, and the obstacle is at least as tall
      // (then, nearer, it covers the target's whole height in the image).
      hidden = t.occluded && olo <= tlo && ohi >= thi && cfg.field.obstacle_height >= ht;
    }
  }
  if (pts.empty()) {
    t.kind = Truth::OutOfView;  // wholly behind the camera
    return t;
  }
  if (!all_front) {
    t.kind = Truth::Partly;  // partly behind the camera (the robot is next to it): no exact silhouette
    return t;
  }
  if (!any_inside) {
    t.kind = Truth::OutOfView;
    return t;
  }
  if (hidden) {
    t.kind = Truth::Hidden;
    return t;
  }
  if (!all_inside || t.occluded) {
    t.kind = Truth::Partly;
    return t;
  }
  t.kind = Truth::FullyInView;
  double area = 0, cu = 0, vmin = 1e9, vmax = -1e9;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2& a = poly[i];
    const P2& b = poly[(i + 1) % poly.size()];
    const double cr = a.u * b.v - b.u * a.v;
    area += cr;
    cu += (a.u + b.u) * cr;
    vmin = std::min(vmin, a.v);
    vmax = std::max(vmax, a.v);
  }
  t.x_norm = cu / (3.0 * area) / w;
  t.size = (vmax - vmin) / h;
  return t;
}

// Distance [px] of a value from the threshold between two classes, when they differ.
double thresholdMargin(const vision::VisionStateConfig& c, const Truth& t, int truth_state, int got_state, int w,
                       int h, std::string& which) {
  double m = INFINITY;
  if (vision::statePosition(truth_state) != vision::statePosition(got_state)) {
    which = "position";
    m = std::min(std::fabs(t.x_norm - c.position_left_max), std::fabs(t.x_norm - c.position_right_min)) * w;
  }
  if (vision::stateSize(truth_state) != vision::stateSize(got_state)) {
    which = which.empty() ? "size" : "position+size";
    m = std::max(m == INFINITY ? 0.0 : m,
                 std::min(std::fabs(t.size - c.size_medium_min), std::fabs(t.size - c.size_large_min)) * h);
  }
  return m;
}

/** One scenario's detection as a JSON line (what --detections writes and --compare reads). */
json detectionLine(long long i, const vision::Detection& d, int state) {
  return {{"scenario", i},
          {"visible", d.visible},
          {"area", d.area},
          {"bbox", {d.bbox.x, d.bbox.y, d.bbox.width, d.bbox.height}},
          {"cx", d.cx},
          {"cy", d.cy},
          {"size_height", d.size_height},
          {"state", state}};
}

std::vector<json> readDetections(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::vector<json> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      out.push_back(json::parse(line));
    } catch (const json::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not a JSON line: " + e.what());
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"scenarios", "seed", "noise", "width", "height", "config", "tracker", "show",
                                          "detections", "compare", "config-dir", "profile"});
    sim::SimConfig cfg = cli::loadSimConfig(args);
    if (args.has("noise")) cfg.camera.noise_stddev = args.number("noise", 0);
    if (args.has("width")) cfg.camera.width = static_cast<int>(args.integer("width", cfg.camera.width));
    if (args.has("height")) cfg.camera.height = static_cast<int>(args.integer("height", cfg.camera.height));
    cfg.check();
    const long long n = args.integer("scenarios", 10000);
    const uint64_t seed = static_cast<uint64_t>(args.integer("seed", 1));
    const long long show = args.integer("show", 20);
    if (n < 1) throw cli::UsageError("--scenarios must be >= 1");
    vision::TrackerConfig tcfg;
    cli::configSet(args).load("tracker.yaml", tcfg, false, args.str("tracker"));
    tcfg.check();

    sim::CameraModel cam(cfg.camera, cfg.field);
    sim::ScenarioGenerator gen(cfg, seed);
    std::mt19937_64 rng(seed ^ 0x5eedULL), noise(seed + 17);
    std::uniform_real_distribution<double> distance(0.5, 3.0);
    vision::BlobTracker tracker(tcfg);
    vision::PlainHsvTracker plain(tcfg);
    vision::VisionState vs(tcfg.state);
    const int w = cfg.camera.width, h = cfg.camera.height;

    long long full = 0, agree = 0, partly = 0, partly_seen = 0, out = 0, false_detections = 0, plain_agree = 0;
    long long occluded = 0, hidden_frames = 0;
    json listed_false = json::array();
    std::map<std::string, long long> causes;
    std::map<std::string, long long> truth_states;
    json listed = json::array();
    const std::string detections_path = args.str("detections");
    std::string detections_out;
    std::vector<json> before;
    if (args.has("compare")) {
      before = readDetections(args.str("compare"));
      if (static_cast<long long>(before.size()) != n) {
        throw std::runtime_error("--compare: '" + args.str("compare") + "' holds " + std::to_string(before.size()) +
                                 " scenarios, this run " + std::to_string(n) + " (use the same --scenarios and --seed)");
      }
    }
    long long changed = 0, state_changed = 0, changed_fully_in_view = 0;
    json listed_changed = json::array();
    cv::Mat image;
    for (long long i = 0; i < n; ++i) {
      if (i > 0 && i % 500 == 0) std::cerr << "vision_accuracy: " << i << " / " << n << "\n";
      const sim::Scenario sc = i % 2 == 0 ? gen.next() : gen.nextAtDistance(distance(rng), 0.5);
      cam.render(sc, sc.robot, image, cfg.camera.noise_stddev > 0 ? &noise : nullptr);
      const Truth t = truthFor(cam, cfg, sc);
      const vision::Detection d = tracker.detect(image, vision::Encoding::Bgr8);
      const vision::Detection dp = plain.detect(image, vision::Encoding::Bgr8);
      vs.reset();
      const int got = vs.update(d.visible, d.cx_norm, d.size_measure);
      vs.reset();
      const int got_plain = vs.update(dp.visible, dp.cx_norm, dp.size_measure);
      plain_agree += got == got_plain;
      occluded += t.occluded;
      if (!detections_path.empty() || !before.empty()) {
        const json line = detectionLine(i, d, got);
        if (!detections_path.empty()) detections_out += line.dump() + "\n";
        if (!before.empty() && before[i] != line) {
          ++changed;
          state_changed += before[i].value("state", -1) != got;
          changed_fully_in_view += t.kind == Truth::FullyInView;
          if (static_cast<long long>(listed_changed.size()) < show) {
            listed_changed.push_back({{"scenario", i}, {"truth", kindName(t.kind)}, {"before", before[i]}, {"now", line}});
          }
        }
      }
      if (t.kind == Truth::OutOfView || t.kind == Truth::Hidden) {
        ++(t.kind == Truth::OutOfView ? out : hidden_frames);
        if (d.visible) {
          ++false_detections;
          if (static_cast<long long>(listed_false.size()) < show) {
            listed_false.push_back({{"scenario", i},
                                    {"truth", kindName(t.kind)},
                                    {"robot", {sc.robot.x, sc.robot.y, sc.robot.theta}},
                                    {"target", {sc.target_x, sc.target_y}},
                                    {"obstacle", {sim::shapeName(sc.obstacle.shape), sc.obstacle.x, sc.obstacle.y,
                                                  sc.obstacle.width, sc.obstacle.height, sc.obstacle.theta}},
                                    {"tracker_bbox", {d.bbox.x, d.bbox.y, d.bbox.width, d.bbox.height}},
                                    {"tracker_area", d.area}});
          }
        }
        continue;
      }
      if (t.kind == Truth::Partly) {
        ++partly;
        partly_seen += d.visible;
        continue;
      }
      ++full;
      const int truth = vs.seenStateFor(t.x_norm, t.size);
      ++truth_states[vision::stateName(truth)];
      if (got == truth) {
        ++agree;
        continue;
      }
      std::string which;
      const double margin = d.visible ? thresholdMargin(tcfg.state, t, truth, got, w, h, which) : INFINITY;
      const std::string cause = !d.visible ? "not detected" : (margin <= 1.5 ? "threshold" : "other");
      ++causes[cause];
      if (static_cast<long long>(listed.size()) < show) {
        listed.push_back({{"scenario", i},
                          {"robot", {sc.robot.x, sc.robot.y, sc.robot.theta}},
                          {"target", {sc.target_x, sc.target_y}},
                          {"truth", vision::stateName(truth)},
                          {"tracker", vision::stateName(got)},
                          {"true_x_norm", t.x_norm},
                          {"true_size", t.size},
                          {"tracker_x_norm", d.cx_norm},
                          {"tracker_size", d.size_measure},
                          {"differs_in", which},
                          {"margin_px", std::isfinite(margin) ? json(margin) : json(nullptr)},
                          {"cause", cause}});
      }
    }
    if (!detections_path.empty()) writeFileAtomically(detections_path, detections_out);
    json j;
    j["scenarios"] = n;
    j["resolution"] = std::to_string(w) + "x" + std::to_string(h);
    j["subsample"] = tracker.subsampleFor(w, h);
    j["noise_stddev"] = cfg.camera.noise_stddev;
    j["fully_in_view"] = full;
    j["agree"] = agree;
    j["agreement"] = full ? static_cast<double>(agree) / full : 0.0;
    j["disagreements"] = full - agree;
    j["disagreement_causes"] = causes;
    j["true_states"] = truth_states;
    j["partly_in_view_or_occluded"] = partly;
    j["partly_detected"] = partly_seen;
    j["occluded"] = occluded;
    j["out_of_view"] = out;
    j["hidden_behind_obstacle"] = hidden_frames;
    j["false_detections"] = false_detections;
    j["listed_false_detections"] = listed_false;
    j["agreement_with_plain_hsv"] = static_cast<double>(plain_agree) / n;
    j["listed"] = listed;
    if (!before.empty()) {
      j["compared_with"] = args.str("compare");
      j["detections_changed"] = changed;
      j["states_changed"] = state_changed;
      j["changed_fully_in_view"] = changed_fully_in_view;
      j["listed_changes"] = listed_changed;
      std::cerr << "vision_accuracy: " << changed << " detections (" << state_changed << " states) differ from '"
                << args.str("compare") << "'\n";
    }
    std::cerr << "vision_accuracy: " << agree << " / " << full << " fully-in-view frames agree ("
              << (full ? 100.0 * agree / full : 0.0) << " %), " << false_detections << " false detections in "
              << out + hidden_frames << " frames without the target in sight\n";
    std::cout << j.dump() << std::endl;
    return 0;
  });
}
