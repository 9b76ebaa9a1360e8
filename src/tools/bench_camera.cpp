// yamabico_bench_camera: the tracker and the plain HSV pipeline side by side on camera-like images
// (vision/camera_like_scene.h: highlights, occluders, edges, distractors, colour casts, gain, blur,
// noise, JPEG) against their exact ground truth.
//
//   yamabico bench camera [--split held-out|tuning] [--frames N] [--seed S] [--width W --height H]
//                         [--config TRACKER_YAML] [--paint B,G,R] [--show K] [--images DIR]
//                         [--calibrate K]
//
// A frame is right when the pipeline says whether the target is in view as the truth does and, when it
// is, its centre (cx_norm) lies within --tolerance-x of the true one (a fraction of the image width)
// and its size measure within --tolerance-size (a fraction of the height). The vision state then
// equals the true state, or differs only where the truth lies within that tolerance of a threshold;
// the strict state agreement is reported beside it. Report on the held-out split; the tuning split is
// for developing the tracker. Frame i of a split is drawn from streamSeed(S, i, stream of the split),
// S = --seed (default 1): the held-out frames of another seed (--seed 2, ...) are a fresh held-out set,
// disjoint from seed 1's, with the same held-out materials. --calibrate K first runs the colour calibration (vision/
// colour_calibration.h) on K tuning-split frames with the target well in view, each with the middle
// half of the target's box as the ROI a user would draw, and measures with the calibrated bounds (with
// --paint: a target in a colour the shipped box misses). Progress on stderr; the last line of stdout
// is the JSON.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "yamabico_rl/common/atomic_file.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/camera_like_scene.h"
#include "yamabico_rl/vision/colour_calibration.h"
#include "yamabico_rl/vision/debug_draw.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

static const char* kUsage =
    "usage: yamabico bench camera [--split held-out|tuning] [--frames N] [--seed S] [--width W --height H]\n"
    "                             [--config TRACKER_YAML] [--paint B,G,R] [--show K] [--images DIR]\n"
    "                             [--tolerance-x X] [--tolerance-size S]\n"
    "  --split S       held-out (default: report on it) or tuning (develop on it)\n"
    "  --frames N      frames (default 3000)\n"
    "  --seed S        seed of the split's frames (default 1; another seed: a fresh set of that split)\n"
    "  --width/--height  image size (default 320x240)\n"
    "  --config FILE   tracker parameters for both pipelines (default config/tracker.yaml)\n"
    "  --paint B,G,R   paint every target this colour instead of the split's paints\n"
    "  --show K        list at most K frames the tracker gets wrong (default 10)\n"
    "  --images DIR    also write each frame as DIR/frame_NNNNN.png, its truth in DIR/truth.jsonl\n"
    "  --tolerance-x X     [-] centre tolerance, fraction of the width (default 0.02)\n"
    "  --tolerance-size S  [-] size tolerance, fraction of the height (default 0.03)\n"
    "  --calibrate K   calibrate the colour bounds on K tuning frames first (ROI: the target's middle)\n";

namespace {

struct Tally {
  long long right = 0, state_exact = 0, missed = 0, false_detections = 0, centre_off = 0, size_off = 0;
  std::vector<double> centre_px, size_px;  // errors on frames where both see the target
  double seconds = 0.0;
  long long per_condition[kNumCameraConditions] = {};
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::floor(p * (v.size() - 1) + 0.5)));
  return v[i];
}

double round3(double v) { return std::round(1000.0 * v) / 1000.0; }

json toJson(const Tally& t, long long n) {
  json j;
  j["right"] = t.right;
  j["right_share"] = round3(100.0 * t.right / n) / 100.0;
  j["state_exact"] = t.state_exact;
  j["state_exact_share"] = round3(100.0 * t.state_exact / n) / 100.0;
  j["missed"] = t.missed;
  j["false_detections"] = t.false_detections;
  j["centre_off"] = t.centre_off;
  j["size_off"] = t.size_off;
  j["centre_error_px"] = {{"p50", round3(percentile(t.centre_px, 0.5))},
                          {"p95", round3(percentile(t.centre_px, 0.95))},
                          {"p99", round3(percentile(t.centre_px, 0.99))},
                          {"max", round3(percentile(t.centre_px, 1.0))}};
  j["size_error_px"] = {{"p50", round3(percentile(t.size_px, 0.5))},
                        {"p95", round3(percentile(t.size_px, 0.95))},
                        {"p99", round3(percentile(t.size_px, 0.99))},
                        {"max", round3(percentile(t.size_px, 1.0))}};
  j["us_per_frame"] = std::round(10.0 * 1e6 * t.seconds / n) / 10.0;
  return j;
}

cv::Vec3b parsePaint(const std::string& s) {
  int b, g, r;
  char tail;
  if (std::sscanf(s.c_str(), "%d,%d,%d%c", &b, &g, &r, &tail) != 3 || b < 0 || g < 0 || r < 0 || b > 255 ||
      g > 255 || r > 255) {
    throw cli::UsageError("--paint expects B,G,R with each 0..255, got '" + s + "'");
  }
  return cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv,
                         {"split", "frames", "seed", "width", "height", "config", "paint", "show", "images",
                          "tolerance-x", "tolerance-size", "calibrate"});
    if (!args.positional().empty()) throw cli::UsageError("unexpected argument '" + args.positional()[0] + "'");
    CameraSplit split;
    try {
      split = parseSplit(args.str("split", "held-out"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(e.what());
    }
    const long long n = args.integer("frames", 3000);
    const uint64_t seed = static_cast<uint64_t>(args.integer("seed", 1));
    const int w = static_cast<int>(args.integer("width", 320)), h = static_cast<int>(args.integer("height", 240));
    const long long show = args.integer("show", 10);
    const double tol_x = args.number("tolerance-x", 0.02), tol_s = args.number("tolerance-size", 0.03);
    if (n < 1) throw cli::UsageError("--frames must be >= 1");
    if (!(tol_x > 0) || !(tol_s > 0)) throw cli::UsageError("the tolerances must be > 0");
    TrackerConfig config;
    loadYamlParams(args.str("config", cli::configPath("tracker.yaml")), config);
    config.check();
    CameraLikeScenes scenes(split, seed, w, h);
    if (args.has("paint")) scenes.setPaint(parsePaint(args.str("paint")));
    json calibration;
    if (args.has("calibrate")) {
      const long long k = args.integer("calibrate", 0);
      if (k < 1) throw cli::UsageError("--calibrate expects a number of frames >= 1");
      CameraLikeScenes tuning(CameraSplit::Tuning, 1, w, h);
      if (args.has("paint")) tuning.setPaint(parsePaint(args.str("paint")));
      std::vector<CalibrationImage> images;
      json used = json::array();
      const double min_area = 0.025 * w * h;  // the target well in view: a user's calibration shots
      for (uint64_t i = 0; static_cast<long long>(images.size()) < k; ++i) {
        const CameraLikeFrame f = tuning.frame(i);
        if (!f.truth.visible || f.truth.area < min_area) continue;
        const cv::Rect& b = f.truth.bbox;
        images.push_back({"tuning frame " + std::to_string(i), f.image,
                          cv::Rect(b.x + b.width / 4, b.y + b.height / 4, std::max(1, b.width / 2),
                                   std::max(1, b.height / 2))});
        used.push_back(i);
      }
      const CalibrationResult r = calibrateColour(images);
      config = withCalibration(config, r);
      calibration = {{"tuning_frames", used},
                     {"hue_min", r.hue_min}, {"hue_max", r.hue_max}, {"sat_min", r.sat_min},
                     {"val_min", r.val_min}, {"coverage", r.coverage}, {"outside", r.outside},
                     {"warnings", r.warnings}};
      std::cerr << "bench camera: calibrated on " << k << " tuning frames: hue " << r.hue_min << ".." << r.hue_max
                << ", saturation >= " << r.sat_min << ", value >= " << r.val_min << "\n";
    }
    const std::string images = args.str("images");
    if (!images.empty()) makeDirectories(images);
    cv::setNumThreads(1);

    BlobTracker tracker(config);
    PlainHsvTracker plain(config);
    VisionState vs(config.state);
    auto stateOf = [&vs](bool visible, double x, double s) {
      vs.reset();
      return vs.update(visible, x, s);
    };
    Tally tally[2];
    long long frames_with[kNumCameraConditions] = {};
    long long with_target = 0, pieces_merged = 0;
    json listed = json::array();
    std::string truth_lines;

    for (long long i = 0; i < n; ++i) {
      if (i > 0 && i % 500 == 0) std::cerr << "bench camera: " << i << " / " << n << "\n";
      const CameraLikeFrame f = scenes.frame(static_cast<uint64_t>(i));
      const CameraLikeTruth& t = f.truth;
      with_target += t.visible;
      for (int c = 0; c < kNumCameraConditions; ++c) frames_with[c] += f.has(c);
      const int truth_state = stateOf(t.visible, t.cx_norm, t.size_measure);
      Detection d[2];
      auto t0 = Clock::now();
      d[0] = tracker.detect(f.image, Encoding::Bgr8);
      auto t1 = Clock::now();
      d[1] = plain.detect(f.image, Encoding::Bgr8);
      auto t2 = Clock::now();
      tally[0].seconds += std::chrono::duration<double>(t1 - t0).count();
      tally[1].seconds += std::chrono::duration<double>(t2 - t1).count();
      pieces_merged += d[0].pieces > 1;
      for (int k = 0; k < 2; ++k) {
        Tally& a = tally[k];
        const Detection& e = d[k];
        const int state = stateOf(e.visible, e.cx_norm, e.size_measure);
        a.state_exact += state == truth_state;
        const Verdict v = judge(t, e.visible, e.cx_norm, e.size_measure, tol_x, tol_s);
        const bool right = v == Verdict::Right;
        a.missed += v == Verdict::Missed;
        a.false_detections += v == Verdict::FalseDetection;
        a.centre_off += v == Verdict::CentreOff || v == Verdict::CentreAndSizeOff;
        a.size_off += v == Verdict::SizeOff || v == Verdict::CentreAndSizeOff;
        if (t.visible && e.visible) {
          a.centre_px.push_back(std::fabs(e.cx_norm - t.cx_norm) * w);
          a.size_px.push_back(std::fabs(e.size_measure - t.size_measure) * h);
        }
        const std::string why = verdictName(v);
        a.right += right;
        for (int c = 0; c < kNumCameraConditions; ++c) a.per_condition[c] += right && f.has(c);
        if (!right && k == 0 && static_cast<long long>(listed.size()) < show) {
          json conds = json::array();
          for (int c = 0; c < kNumCameraConditions; ++c) {
            if (f.has(c)) conds.push_back(conditionName(c));
          }
          listed.push_back({{"frame", i},
                            {"wrong", why},
                            {"conditions", conds},
                            {"truth", {{"visible", t.visible}, {"cx_norm", t.cx_norm}, {"size", t.size_measure},
                                       {"state", stateName(truth_state)}}},
                            {"tracker", {{"visible", e.visible}, {"cx_norm", e.cx_norm}, {"size", e.size_measure},
                                         {"pieces", e.pieces}, {"state", stateName(state)}}}});
        }
      }
      if (!images.empty()) {
        char name[64];
        std::snprintf(name, sizeof(name), "frame_%05lld.png", i);
        std::vector<uchar> png;
        cv::imencode(".png", f.image, png);
        writeFileAtomically(images + "/" + name, std::string(png.begin(), png.end()));
        json line = {{"file", name},       {"visible", t.visible}, {"cx", t.cx},
                     {"cy", t.cy},         {"bbox", {t.bbox.x, t.bbox.y, t.bbox.width, t.bbox.height}},
                     {"area", t.area},     {"size_measure", t.size_measure},
                     {"state", stateName(truth_state)}};
        truth_lines += line.dump() + "\n";
      }
    }
    if (!images.empty()) writeFileAtomically(images + "/truth.jsonl", truth_lines);

    json j;
    j["split"] = splitName(split);
    j["frames"] = n;
    j["frames_with_target"] = with_target;
    j["seed"] = seed;
    j["resolution"] = std::to_string(w) + "x" + std::to_string(h);
    j["tolerance"] = {{"x", tol_x}, {"size", tol_s}, {"x_px", tol_x * w}, {"size_px", tol_s * h}};
    j["tracker"] = toJson(tally[0], n);
    j["tracker"]["frames_with_pieces_merged"] = pieces_merged;
    j["plain_hsv"] = toJson(tally[1], n);
    json conds;
    for (int c = 0; c < kNumCameraConditions; ++c) {
      conds[conditionName(c)] = {{"frames", frames_with[c]},
                                 {"tracker_right", tally[0].per_condition[c]},
                                 {"plain_hsv_right", tally[1].per_condition[c]}};
    }
    j["conditions"] = conds;
    if (!calibration.is_null()) j["calibration"] = calibration;
    j["listed"] = listed;
    std::cerr << "bench camera (" << splitName(split) << ", " << j["resolution"].get<std::string>() << "): tracker "
              << tally[0].right << " / " << n << " right (" << 100.0 * tally[0].right / n << " %), plain HSV "
              << tally[1].right << " / " << n << " (" << 100.0 * tally[1].right / n << " %)\n";
    std::cout << j.dump() << std::endl;
    return 0;
  });
}
