// The colour calibration: a box proposed from a few camera-like images of a target in a colour the
// shipped box misses (magenta) makes the tracker find it on other images (another split); refusals;
// and `yamabico track --calibrate` end to end: masks beside the images, a tracker.yaml that loads.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "yamabico_rl/common/yaml_params.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/camera_like_scene.h"
#include "yamabico_rl/vision/colour_calibration.h"
#include "yamabico_rl/vision/synthetic_scene.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

namespace {

const cv::Vec3b kMagenta{190, 50, 170};  // hue 146: no material of the generator is near it

// The truth's box shrunk to its middle half: a rectangle a user would draw on the target.
cv::Rect innerRoi(const CameraLikeTruth& t) {
  return cv::Rect(t.bbox.x + t.bbox.width / 4, t.bbox.y + t.bbox.height / 4, std::max(1, t.bbox.width / 2),
                  std::max(1, t.bbox.height / 2));
}

double rightShare(const CameraLikeScenes& scenes, const TrackerConfig& c, int n) {
  BlobTracker tracker(c);
  int right = 0;
  for (int i = 0; i < n; ++i) {
    const CameraLikeFrame f = scenes.frame(static_cast<uint64_t>(i));
    const Detection d = tracker.detect(f.image, Encoding::Bgr8);
    right += judge(f.truth, d.visible, d.cx_norm, d.size_measure, 0.02, 0.03) == Verdict::Right;
  }
  return static_cast<double>(right) / n;
}

std::vector<CalibrationImage> calibrationImages(int count) {
  CameraLikeScenes scenes(CameraSplit::Tuning, 5, 320, 240);
  scenes.setPaint(kMagenta);
  std::vector<CalibrationImage> out;
  for (uint64_t i = 0; static_cast<int>(out.size()) < count; ++i) {
    const CameraLikeFrame f = scenes.frame(i);
    if (!f.truth.visible || f.truth.area < 2000) continue;
    out.push_back(CalibrationImage{"frame " + std::to_string(i), f.image, innerRoi(f.truth)});
  }
  return out;
}

std::string run(const std::string& cmd, int* status) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[512];
  while (p && fgets(buf, sizeof(buf), p)) out += buf;
  const int s = p ? pclose(p) : -1;
  *status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

}  // namespace

TEST(ColourCalibration, ABoxFromFourImagesFindsTheTargetElsewhere) {
  const CalibrationResult r = calibrateColour(calibrationImages(4));
  EXPECT_NEAR(r.hue_peak, 146, 4);
  EXPECT_LE(r.hue_min, 140);
  EXPECT_GE(r.hue_max, 150);
  EXPECT_GT(r.hue_min, 120);  // blue (hue ~110) stays out
  EXPECT_LT(r.hue_max, 170);  // red stays out
  EXPECT_GE(r.coverage, 0.9);
  EXPECT_LE(r.outside, 0.005);
  ASSERT_EQ(r.images.size(), 4u);
  for (const auto& s : r.images) EXPECT_GT(s.target_pixels, 0);

  // On the held-out split, with the same paint: the shipped box sees nothing, the calibrated one the
  // target, as the shipped box does a yellow one.
  CameraLikeScenes held_out(CameraSplit::HeldOut, 1, 320, 240);
  held_out.setPaint(kMagenta);
  const TrackerConfig shipped;
  const TrackerConfig calibrated = withCalibration(shipped, r);
  EXPECT_EQ(calibrated.merge_gap, shipped.merge_gap);  // only the six colour bounds change
  EXPECT_EQ(calibrated.state.size_large_min, shipped.state.size_large_min);
  EXPECT_LT(rightShare(held_out, shipped, 150), 0.15);  // only the frames without a target
  EXPECT_GE(rightShare(held_out, calibrated, 150), 0.95);
}

TEST(ColourCalibration, HighlightsAndBackgroundInTheRoiDoNotWidenTheBox) {
  // An ROI larger than the target (a quarter of it background) with a white highlight stripe.
  SyntheticScene s;
  s.target = kMagenta;
  s.target_cx = 0.5;
  s.target_height = 0.6;
  s.target_width = 0.36;
  s.target_bottom = 0.75;
  s.patches.push_back(SyntheticPatch{cv::Rect2d(0.52, 0.15, 0.04, 0.6), colours::kWhite, true});
  cv::Mat img;
  renderSyntheticScene(s, 320, 240, img);
  const CalibrationResult r = calibrateColour({{"synthetic", img, cv::Rect(100, 30, 120, 160)}});
  EXPECT_GE(r.sat_min, 100);  // the white stripe and the grey floor did not vote
  EXPECT_GE(r.hue_min, 135);
  EXPECT_LE(r.hue_max, 158);
  const cv::Mat m = calibrationMask(img, r);
  EXPECT_EQ(m.at<uint8_t>(120, 140), 255);  // on the target
  EXPECT_EQ(m.at<uint8_t>(120, 174), 0);    // on the stripe
  EXPECT_EQ(m.at<uint8_t>(220, 10), 0);     // the floor
}

TEST(ColourCalibration, RefusesWhatItCannotUse) {
  EXPECT_THROW(calibrateColour({}), std::invalid_argument);
  const cv::Mat grey(100, 100, CV_8UC3, cv::Scalar(128, 128, 128));
  try {
    calibrateColour({{"grey", grey, cv::Rect(10, 10, 50, 50)}});
    FAIL() << "a grey ROI gave a box";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no pixel in the ROIs has a colour"), std::string::npos) << e.what();
  }
  EXPECT_THROW(calibrateColour({{"outside", grey, cv::Rect(200, 200, 10, 10)}}), std::invalid_argument);
  EXPECT_THROW(calibrateColour({{"mono", cv::Mat(50, 50, CV_8UC1, cv::Scalar(0)), cv::Rect(0, 0, 10, 10)}}),
               std::invalid_argument);
  // A red target whose hues lie on both sides of 0 / 180.
  cv::Mat red(100, 100, CV_8UC3, cv::Scalar(128, 128, 128));
  red(cv::Rect(10, 10, 40, 80)).setTo(cv::Scalar(40, 0, 230));   // hue 177
  red(cv::Rect(50, 10, 40, 80)).setTo(cv::Scalar(0, 40, 230));   // hue 5
  try {
    calibrateColour({{"red", red, cv::Rect(10, 10, 80, 80)}});
    FAIL() << "a box across hue 0 was proposed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("straddle red"), std::string::npos) << e.what();
  }
}

TEST(ColourCalibration, WarnsWhenTheBackgroundHasTheTargetsColour) {
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(190, 50, 170));  // all magenta
  const CalibrationResult r = calibrateColour({{"all magenta", img, cv::Rect(70, 50, 20, 20)}});
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_GT(r.outside, 0.5);
}

TEST(TrackCalibrate, WritesMasksAndATrackerYamlThatTheTrackerLoads) {
  char tmpl[] = "/tmp/yamabico_calibrate_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  const std::vector<CalibrationImage> images = calibrationImages(4);
  std::string files, rois;
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string f = dir + "/target_" + std::to_string(i) + ".png";
    ASSERT_TRUE(cv::imwrite(f, images[i].bgr));
    files += " " + f;
    const cv::Rect& r = images[i].roi;
    rois += " --roi " + std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.width) + "," +
            std::to_string(r.height);
  }
  const std::string tool = YAMABICO_TRACK_TOOL;
  const std::string out = dir + "/mine.yaml";
  int status = 0;
  std::string text = run(tool + " --calibrate" + files + rois + " --out " + out, &status);
  ASSERT_EQ(status, 0) << text;
  EXPECT_NE(text.find("\"calibrated\""), std::string::npos) << text;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat m = cv::imread(dir + "/target_" + std::to_string(i) + "_mask.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(m.empty()) << i;
    EXPECT_EQ(m.size(), images[i].bgr.size());
    const cv::Rect& r = images[i].roi;
    EXPECT_EQ(m.at<uint8_t>(r.y + r.height / 2, r.x + r.width / 2), 255) << i;  // the ROI's middle is the target
  }
  TrackerConfig loaded;
  loadYamlParams(out, loaded);  // every key known, nothing else
  loaded.check();
  EXPECT_NEAR((loaded.hue_min + loaded.hue_max) / 2.0, 146, 5);
  EXPECT_EQ(loaded.merge_gap, TrackerConfig().merge_gap);
  // track --config with it finds a magenta target the shipped config does not.
  CameraLikeScenes other(CameraSplit::HeldOut, 3, 320, 240);
  other.setPaint(kMagenta);
  std::string probe;
  for (uint64_t i = 0; probe.empty(); ++i) {
    const CameraLikeFrame f = other.frame(i);
    if (f.truth.visible && f.truth.area > 3000 && !f.has(kCondEdge) && !f.has(kCondSideOccluder)) {
      probe = dir + "/probe.png";
      ASSERT_TRUE(cv::imwrite(probe, f.image));
    }
  }
  text = run(tool + " " + probe + " --config " + out, &status);
  EXPECT_EQ(status, 0) << text;
  EXPECT_NE(text.find("\"visible\":true"), std::string::npos) << text;
  text = run(tool + " " + probe, &status);
  EXPECT_NE(text.find("\"visible\":false"), std::string::npos) << text;
  // Usage errors: ROIs that do not match the images, --select without a display, --roi alone.
  text = run(tool + " --calibrate" + files + " --roi 1,1,5,5 --roi 2,2,5,5", &status);
  EXPECT_EQ(status, 2) << text;
  EXPECT_NE(text.find("one --roi for every image or one per image"), std::string::npos) << text;
  text = run("env -u DISPLAY " + tool + " --calibrate" + files + " --select", &status);
  EXPECT_EQ(status, 2) << text;
  EXPECT_NE(text.find("needs a display"), std::string::npos) << text;
  text = run(tool + " " + probe + " --roi 1,1,5,5", &status);
  EXPECT_EQ(status, 2) << text;
  std::system(("rm -rf " + dir).c_str());
}
