// The camera-like image generator: reproducible frames, disjoint splits, truth that matches its mask,
// every condition drawn, and the tracker against the plain pipeline on the tuning split (the
// held-out split is for the benchmark's figures only).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <set>
#include <stdexcept>
#include <tuple>

#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/camera_like_scene.h"

using namespace yamabico_rl::vision;

TEST(CameraLikeScenes, TheSameFrameEveryTime) {
  const CameraLikeScenes a(CameraSplit::Tuning, 1, 320, 240), b(CameraSplit::Tuning, 1, 320, 240);
  for (uint64_t i : {0u, 7u, 123u}) {
    const CameraLikeFrame f = a.frame(i), g = b.frame(i), h = a.frame(i);
    ASSERT_EQ(f.image.size(), cv::Size(320, 240));
    ASSERT_EQ(f.image.type(), CV_8UC3);
    EXPECT_EQ(cv::norm(f.image, g.image, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(cv::norm(f.image, h.image, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(f.conditions, g.conditions);
    EXPECT_EQ(f.truth.area, g.truth.area);
  }
  // Another seed, another frame.
  const CameraLikeScenes c(CameraSplit::Tuning, 2, 320, 240);
  EXPECT_GT(cv::norm(a.frame(0).image, c.frame(0).image, cv::NORM_L1), 0.0);
}

TEST(CameraLikeScenes, SplitsHaveDisjointFramesAndPaints) {
  const CameraLikeScenes tuning(CameraSplit::Tuning, 1, 160, 120), held_out(CameraSplit::HeldOut, 1, 160, 120);
  std::set<std::tuple<int, int, int>> pt, ph;
  for (uint64_t i = 0; i < 200; ++i) {
    const CameraLikeFrame a = tuning.frame(i), b = held_out.frame(i);
    EXPECT_GT(cv::norm(a.image, b.image, cv::NORM_L1), 0.0) << i;
    pt.insert({a.paint[0], a.paint[1], a.paint[2]});
    ph.insert({b.paint[0], b.paint[1], b.paint[2]});
  }
  EXPECT_EQ(pt.size(), 4u);
  EXPECT_EQ(ph.size(), 4u);
  for (const auto& p : pt) EXPECT_EQ(ph.count(p), 0u);
  EXPECT_EQ(parseSplit("tuning"), CameraSplit::Tuning);
  EXPECT_EQ(parseSplit("held-out"), CameraSplit::HeldOut);
  EXPECT_THROW(parseSplit("test"), std::invalid_argument);
  EXPECT_THROW(CameraLikeScenes(CameraSplit::Tuning, 1, 16, 16), std::invalid_argument);
}

TEST(CameraLikeScenes, TruthMatchesItsMaskAndEveryConditionOccurs) {
  const CameraLikeScenes scenes(CameraSplit::Tuning, 3, 320, 240);
  int seen[kNumCameraConditions] = {};
  for (uint64_t i = 0; i < 400; ++i) {
    const CameraLikeFrame f = scenes.frame(i);
    for (int c = 0; c < kNumCameraConditions; ++c) seen[c] += f.has(c);
    const CameraLikeTruth& t = f.truth;
    ASSERT_EQ(f.truth_mask.size(), f.image.size());
    EXPECT_EQ(t.area, cv::countNonZero(f.truth_mask)) << i;
    if (f.has(kCondNoTarget)) {
      EXPECT_FALSE(t.visible) << i;
      continue;
    }
    // A part of the target is always in view (border and side obstacle leave a quarter of its width).
    ASSERT_TRUE(t.visible) << i;
    EXPECT_EQ(t.bbox, cv::boundingRect(f.truth_mask)) << i;
    EXPECT_EQ(t.size_height, t.bbox.height);
    EXPECT_DOUBLE_EQ(t.size_measure, t.bbox.height / 240.0);
    EXPECT_DOUBLE_EQ(t.cx_norm, (t.cx + 0.5) / 320.0);
    EXPECT_GE(t.cx, t.bbox.x);
    EXPECT_LE(t.cx, t.bbox.x + t.bbox.width - 1);
    if (f.has(kCondEdge) && !f.has(kCondSideOccluder)) {
      EXPECT_TRUE(t.bbox.x == 0 || t.bbox.x + t.bbox.width == 320) << i;
    }
  }
  for (int c = 0; c < kNumCameraConditions; ++c) EXPECT_GT(seen[c], 0) << conditionName(c);
}

TEST(CameraLikeScenes, APaintOfOnesOwn) {
  CameraLikeScenes scenes(CameraSplit::HeldOut, 1, 160, 120);
  scenes.setPaint(cv::Vec3b(40, 120, 230));
  for (uint64_t i = 0; i < 5; ++i) EXPECT_EQ(scenes.frame(i).paint, cv::Vec3b(40, 120, 230));
}

TEST(CameraLikeScenes, Judge) {
  CameraLikeTruth t;
  EXPECT_EQ(judge(t, false, 0, 0, 0.02, 0.03), Verdict::Right);
  EXPECT_EQ(judge(t, true, 0.5, 0.5, 0.02, 0.03), Verdict::FalseDetection);
  t.visible = true;
  t.cx_norm = 0.5;
  t.size_measure = 0.4;
  EXPECT_EQ(judge(t, false, 0, 0, 0.02, 0.03), Verdict::Missed);
  EXPECT_EQ(judge(t, true, 0.515, 0.42, 0.02, 0.03), Verdict::Right);
  EXPECT_EQ(judge(t, true, 0.53, 0.42, 0.02, 0.03), Verdict::CentreOff);
  EXPECT_EQ(judge(t, true, 0.5, 0.2, 0.02, 0.03), Verdict::SizeOff);
  EXPECT_EQ(judge(t, true, 0.7, 0.2, 0.02, 0.03), Verdict::CentreAndSizeOff);
}

TEST(CameraLikeScenes, TheTrackerBeatsThePlainPipelineOnTheTuningSplit) {
  // A guard on the split the tracker was developed on (docs/BENCHMARKS.md has the held-out figures).
  const CameraLikeScenes scenes(CameraSplit::Tuning, 1, 320, 240);
  BlobTracker tracker;
  PlainHsvTracker plain;
  int right = 0, plain_right = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const CameraLikeFrame f = scenes.frame(static_cast<uint64_t>(i));
    const Detection d = tracker.detect(f.image, Encoding::Bgr8), p = plain.detect(f.image, Encoding::Bgr8);
    right += judge(f.truth, d.visible, d.cx_norm, d.size_measure, 0.02, 0.03) == Verdict::Right;
    plain_right += judge(f.truth, p.visible, p.cx_norm, p.size_measure, 0.02, 0.03) == Verdict::Right;
  }
  EXPECT_GE(right, 0.96 * n);
  EXPECT_LE(plain_right, 0.85 * n);
}
