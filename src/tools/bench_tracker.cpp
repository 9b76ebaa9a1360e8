// yamabico_bench_tracker: frames per second on one core of the fast BlobTracker and of the plain
// cvtColor(HSV) + inRange + connectedComponentsWithStats pipeline, on the same frames, side by side,
// at 160x120, 320x240 and 640x480; and how often the two agree on the vision state.
//
//   yamabico bench tracker [--frames N] [--rounds R] [--seed S] [--noise SIGMA] [--config TRACKER_YAML]
//
// Frames (--source sim, the default): N random scenarios of the simulator's generator (every other
// one with the robot facing the target at 0.5 .. 3 m, as yamabico_bench_vision_accuracy does),
// rendered by sim::CameraModel at each resolution; then the same with the camera's pixel noise of
// SIGMA (default 8), standing for real camera images. --source synthetic uses the tracker's own
// synthetic scenes instead (barrel-shaped target, occluders, non-yellow distractors); --source camera
// the camera-like images of vision/camera_like_scene.h (held-out split; highlights, occluders, casts,
// blur, noise, JPEG: no flat colours to skip, and no second, noisy pass). Each tracker
// runs over all frames once per round, alternating; the figure is the median round. Progress on
// stderr, one JSON object on the last line of stdout.
#include <opencv2/core.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "cli.h"
#include "yamabico_rl/sim/camera_model.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/camera_like_scene.h"
#include "yamabico_rl/vision/synthetic_scene.h"
#include "yamabico_rl/vision/vision_state.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;
using Clock = std::chrono::steady_clock;

namespace {

template <class Tracker>
double timeRound(Tracker& tracker, const std::vector<cv::Mat>& frames, std::vector<Detection>& out) {
  out.resize(frames.size());
  const auto t0 = Clock::now();
  for (size_t i = 0; i < frames.size(); ++i) out[i] = tracker.detect(frames[i], Encoding::Bgr8);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

nlohmann::json benchSet(const std::vector<cv::Mat>& frames, const TrackerConfig& config, long long rounds) {
  BlobTracker fast(config);
  PlainHsvTracker plain(config);
  std::vector<Detection> df, dp;
  std::vector<double> tf, tp;
  timeRound(fast, frames, df);  // warm up (allocations, caches)
  timeRound(plain, frames, dp);
  for (long long r = 0; r < rounds; ++r) {
    tf.push_back(timeRound(fast, frames, df));
    tp.push_back(timeRound(plain, frames, dp));
  }
  // Agreement on the vision state (each frame on its own: lost = the default side), on visibility,
  // and the largest differences of the quantities the state is cut on.
  VisionState vs(config.state);
  int agree = 0, agree_visible = 0, both_visible = 0;
  double max_dx = 0, max_ds = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    vs.reset();
    const int sf = vs.update(df[i].visible, df[i].cx_norm, df[i].size_measure);
    vs.reset();
    const int sp = vs.update(dp[i].visible, dp[i].cx_norm, dp[i].size_measure);
    agree += sf == sp;
    agree_visible += df[i].visible == dp[i].visible;
    if (df[i].visible && dp[i].visible) {
      ++both_visible;
      max_dx = std::max(max_dx, std::fabs(df[i].cx_norm - dp[i].cx_norm));
      max_ds = std::max(max_ds, std::fabs(df[i].size_measure - dp[i].size_measure));
    }
  }
  const double n = static_cast<double>(frames.size());
  const double fast_fps = n / median(tf), plain_fps = n / median(tp);
  nlohmann::json j;
  j["tracker_fps"] = std::round(fast_fps);
  j["hsv_fps"] = std::round(plain_fps);
  j["ratio"] = std::round(100.0 * fast_fps / plain_fps) / 100.0;
  j["tracker_us"] = std::round(10.0 * 1e6 / fast_fps) / 10.0;
  j["hsv_us"] = std::round(10.0 * 1e6 / plain_fps) / 10.0;
  j["state_agreement"] = agree / n;
  j["visible_agreement"] = agree_visible / n;
  j["max_cx_norm_diff"] = max_dx;
  j["max_size_measure_diff"] = max_ds;
  j["frames"] = frames.size();
  j["frames_with_target"] = both_visible;
  j["subsample"] = fast.subsampleFor(frames[0].cols, frames[0].rows);
  return j;
}

}  // namespace

static const char* kUsage =
    "usage: yamabico bench tracker [--frames N] [--rounds R] [--seed S] [--noise SIGMA] [--source sim|synthetic|camera]\n"
    "                              [--config TRACKER_YAML] [--sim-config SIM_YAML] [--config-dir DIR] [--profile P]\n"
    "  --frames N     distinct random frames per resolution (default 300)\n"
    "  --rounds R     timed rounds per tracker, alternating; the median counts (default 7)\n"
    "  --seed S       seed of the scenes and the noise (default 1)\n"
    "  --noise SIGMA  Gaussian noise of the second, noisy set of frames; 0 skips it (default 8)\n"
    "  --source S     sim: simulator renderings (default); synthetic: the tracker's synthetic scenes;\n"
    "                 camera: camera-like images (held-out split, no noisy pass)\n"
    "  --config FILE  tracker parameters (default config/tracker.yaml)\n"
    "  --sim-config FILE  simulator parameters for --source sim (default config/sim.yaml)\n"
    YAMABICO_CONFIG_SET_USAGE;

int main(int argc, char** argv) {
  return cli::run(kUsage, [&] {
    const cli::Args args(argc, argv, {"frames", "rounds", "seed", "noise", "config", "source", "sim-config", "config-dir", "profile"});
    const std::string source = args.str("source", "sim");
    if (source != "sim" && source != "synthetic" && source != "camera") {
      throw cli::UsageError("--source takes sim, synthetic or camera");
    }
    struct {
      long long frames, rounds;
      uint64_t seed;
      double noise;
    } opt{args.integer("frames", 300), args.integer("rounds", 7), static_cast<uint64_t>(args.integer("seed", 1)),
          args.number("noise", 8.0)};
    if (opt.frames < 1 || opt.rounds < 1 || opt.noise < 0) {
      throw cli::UsageError("--frames and --rounds must be >= 1, --noise >= 0");
    }
    cv::setNumThreads(1);  // one core: OpenCV must not spread cvtColor / inRange / labelling over threads
    TrackerConfig config;
    const yamabico_rl::ConfigSet configs = yamabico_rl::cli::configSet(args);
    configs.load("tracker.yaml", config, false, args.str("config"));
    config.check();

    std::mt19937_64 rng(opt.seed);
    std::vector<SyntheticScene> scenes;
    std::vector<sim::Scenario> scenarios;
    sim::SimConfig sim_config;
    if (source == "sim") {
      configs.load("sim.yaml", sim_config, false, args.str("sim-config"));
      sim_config.check();
      sim::ScenarioGenerator gen(sim_config, opt.seed);
      std::uniform_real_distribution<double> distance(0.5, 3.0);
      for (long long i = 0; i < opt.frames; ++i) {
        scenarios.push_back(i % 2 == 0 ? gen.next() : gen.nextAtDistance(distance(rng), 0.5));
      }
    } else if (source == "synthetic") {
      for (long long i = 0; i < opt.frames; ++i) scenes.push_back(randomSyntheticScene(rng));
    }

    nlohmann::json result;
    const std::pair<int, int> sizes[] = {{160, 120}, {320, 240}, {640, 480}};
    for (int pass = 0; pass < 2; ++pass) {
      const double noise = pass == 0 ? 0.0 : opt.noise;
      if (pass == 1 && (noise <= 0 || source == "camera")) break;
      for (const auto& [w, h] : sizes) {
        std::mt19937_64 noise_rng(opt.seed + 1);
        std::vector<cv::Mat> frames(opt.frames);
        if (source == "sim") {
          sim::CameraConfig cc = sim_config.camera;
          cc.width = w;
          cc.height = h;
          cc.noise_stddev = noise;
          const sim::CameraModel camera(cc, sim_config.field);
          for (size_t i = 0; i < frames.size(); ++i) {
            camera.render(scenarios[i], scenarios[i].robot, frames[i], noise > 0 ? &noise_rng : nullptr);
          }
        } else if (source == "camera") {
          const CameraLikeScenes camera(CameraSplit::HeldOut, opt.seed, w, h);
          for (size_t i = 0; i < frames.size(); ++i) frames[i] = camera.frame(i).image;
        } else {
          for (size_t i = 0; i < frames.size(); ++i) {
            SyntheticScene s = scenes[i];
            s.noise_stddev = noise;
            renderSyntheticScene(s, w, h, frames[i], &noise_rng);
          }
        }
        const std::string key = std::to_string(w) + "x" + std::to_string(h);
        std::cerr << "benchmarking " << key << (noise > 0 ? " with noise" : "") << " on " << frames.size()
                  << " frames, " << opt.rounds << " rounds ...\n";
        nlohmann::json j = benchSet(frames, config, opt.rounds);
        std::cerr << "  " << j.dump() << "\n";
        if (pass == 0) result[key] = j;
        else result["noisy"][key] = j;
      }
    }
    if (opt.noise > 0 && source != "camera") result["noisy"]["noise_stddev"] = opt.noise;
    result["threads"] = 1;
    result["seed"] = opt.seed;
    result["source"] = source;
    std::cout << result.dump() << std::endl;
    return 0;
  });
}
