// The yellow-blob tracker on synthetic images: the exact colour test, position and size of the
// target (left / centre / right, near / far, occluded from either side, cut by the image border),
// refusal of non-yellow distractors, noise, brightness, encodings, and agreement with the plain
// cvtColor + inRange + connectedComponentsWithStats pipeline.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/debug_draw.h"
#include "yamabico_rl/vision/synthetic_scene.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

namespace {

// Every 24-bit colour once, as a 4096 x 4096 image.
cv::Mat allColours() {
  cv::Mat img(4096, 4096, CV_8UC3);
  for (int y = 0; y < 4096; ++y) {
    uint8_t* p = img.ptr<uint8_t>(y);
    for (int x = 0; x < 4096; ++x) {
      const uint32_t c = static_cast<uint32_t>(y) * 4096 + x;
      p[3 * x] = c & 255;
      p[3 * x + 1] = (c >> 8) & 255;
      p[3 * x + 2] = (c >> 16) & 255;
    }
  }
  return img;
}

struct Truth {
  bool visible = false;
  double cx = 0, cy = 0;
  cv::Rect bbox;
  int area = 0;
};

Truth truthOf(const cv::Mat& mask) {
  Truth t;
  const cv::Moments m = cv::moments(mask, true);
  t.area = static_cast<int>(m.m00);
  if (t.area == 0) return t;
  t.visible = true;
  t.cx = m.m10 / m.m00;
  t.cy = m.m01 / m.m00;
  t.bbox = cv::boundingRect(mask);
  return t;
}

Detection detectScene(const SyntheticScene& s, int w, int h, Truth* truth = nullptr,
                      TrackerConfig c = TrackerConfig()) {
  cv::Mat img, mask;
  std::mt19937_64 rng(7);
  renderSyntheticScene(s, w, h, img, &rng, &mask);
  if (truth) *truth = truthOf(mask);
  BlobTracker tracker(c);
  return tracker.detect(img, Encoding::Bgr8);
}

int stateOf(const Detection& d, const TrackerConfig& c = TrackerConfig()) {
  VisionState vs(c.state);
  return vs.update(d.visible, d.cx_norm, d.size_measure);
}

void expectSame(const Detection& a, const Detection& b, const std::string& what) {
  EXPECT_EQ(a.visible, b.visible) << what;
  EXPECT_EQ(a.area, b.area) << what;
  EXPECT_EQ(a.bbox, b.bbox) << what;
  EXPECT_NEAR(a.cx, b.cx, 1e-9) << what;
  EXPECT_NEAR(a.cy, b.cy, 1e-9) << what;
  EXPECT_DOUBLE_EQ(a.size_measure, b.size_measure) << what;
}

SyntheticScene targetAt(double cx, double height) {
  SyntheticScene s;
  s.target_cx = cx;
  s.target_height = height;
  s.target_width = 0.6 * height;
  s.target_bottom = std::min(1.2, 0.45 + 0.5 * height);
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// The colour test

class ExactHsvTest : public ::testing::TestWithParam<std::array<int, 6>> {};

TEST_P(ExactHsvTest, EqualsCvtColorAndInRangeOnAllColours) {
  static const cv::Mat colours = allColours();
  const auto b = GetParam();
  const HsvThreshold thr(b[0], b[1], b[2], b[3], b[4], b[5]);
  cv::Mat hsv, expected, got;
  cv::cvtColor(colours, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(b[0], b[2], b[4]), cv::Scalar(b[1], b[3], b[5]), expected);
  thr.mask(colours, Encoding::Bgr8, got);  // the row scanner (SIMD prefilter + exact test)
  EXPECT_EQ(cv::countNonZero(expected != got), 0);
  // The per-pixel test, and the rgb8 channel order.
  int wrong = 0;
  for (int y = 0; y < colours.rows; y += 7) {
    const uint8_t* p = colours.ptr<uint8_t>(y);
    const uint8_t* e = expected.ptr<uint8_t>(y);
    for (int x = 0; x < colours.cols; ++x) wrong += thr.contains(p[3 * x], p[3 * x + 1], p[3 * x + 2]) != (e[x] != 0);
  }
  EXPECT_EQ(wrong, 0);
  cv::Mat rgb, got_rgb;
  cv::cvtColor(colours, rgb, cv::COLOR_BGR2RGB);
  thr.mask(rgb, Encoding::Rgb8, got_rgb);
  EXPECT_EQ(cv::countNonZero(expected != got_rgb), 0);
}

INSTANTIATE_TEST_SUITE_P(Boxes, ExactHsvTest,
                         ::testing::Values(std::array<int, 6>{20, 35, 100, 255, 70, 255},  // the default (yellow)
                                           std::array<int, 6>{0, 179, 0, 255, 0, 255},     // everything
                                           std::array<int, 6>{0, 10, 50, 200, 30, 220},    // red, hue 0 included
                                           std::array<int, 6>{25, 95, 1, 254, 1, 254},     // across two sectors
                                           std::array<int, 6>{150, 179, 120, 255, 0, 255}, // wrapped negative hues
                                           std::array<int, 6>{30, 30, 255, 255, 255, 255}));

TEST(Encoding, OnlyBgr8AndRgb8AreAccepted) {
  EXPECT_EQ(parseEncoding("bgr8"), Encoding::Bgr8);
  EXPECT_EQ(parseEncoding("rgb8"), Encoding::Rgb8);
  try {
    parseEncoding("mono8");
    FAIL() << "mono8 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mono8"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("bgr8"), std::string::npos);
  }
  EXPECT_THROW(parseEncoding("BGR8"), std::invalid_argument);
  EXPECT_THROW(parseEncoding("bgra8"), std::invalid_argument);
  BlobTracker t;
  EXPECT_THROW(t.detect(cv::Mat(), Encoding::Bgr8), std::invalid_argument);
  EXPECT_THROW(t.detect(cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)), Encoding::Bgr8), std::invalid_argument);
  EXPECT_THROW(t.detect(cv::Mat(120, 160, CV_8UC4, cv::Scalar(0)), Encoding::Bgr8), std::invalid_argument);
  EXPECT_THROW(t.detect(cv::Mat(120, 160, CV_8UC3, cv::Scalar(0)), std::string("yuv422")), std::invalid_argument);
  PlainHsvTracker p;
  EXPECT_THROW(p.detect(cv::Mat(120, 160, CV_16UC3, cv::Scalar(0)), Encoding::Bgr8), std::invalid_argument);
}

TEST(Encoding, Rgb8ImageGivesTheSameDetection) {
  cv::Mat bgr, rgb;
  renderSyntheticScene(targetAt(0.3, 0.5), 320, 240, bgr);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  BlobTracker t;
  const Detection a = t.detect(bgr, "bgr8");
  const Detection b = t.detect(rgb, "rgb8");
  ASSERT_TRUE(a.visible);
  expectSame(a, b, "rgb8");
  // The wrong order turns yellow into cyan-blue: nothing is found.
  EXPECT_FALSE(t.detect(rgb, "bgr8").visible);
}

TEST(TrackerConfig, BadBoundsAreRefused) {
  TrackerConfig c;
  c.hue_min = 40;
  c.hue_max = 10;
  try {
    BlobTracker t(c);
    FAIL() << "hue_min > hue_max accepted";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("hue_min"), std::string::npos) << e.what();
  }
  c = TrackerConfig();
  c.sat_min = 300;
  EXPECT_THROW(BlobTracker{c}, ParamError);
  c = TrackerConfig();
  c.min_area = -0.1;
  EXPECT_THROW(BlobTracker{c}, ParamError);
  c = TrackerConfig();
  c.subsample = 40;
  EXPECT_THROW(BlobTracker{c}, ParamError);
  // setConfig keeps the old config on error.
  BlobTracker t;
  c = TrackerConfig();
  c.val_min = 200;
  c.val_max = 100;
  EXPECT_THROW(t.setConfig(c), ParamError);
  EXPECT_EQ(t.config().val_min, TrackerConfig().val_min);
}

// ---------------------------------------------------------------------------------------------------------
// Detection, at full resolution (k = 1, 160x120) and with the coarse pass (k = 4, 640x480)

class TrackerAtResolution : public ::testing::TestWithParam<int> {
 protected:
  int w() const { return GetParam(); }
  int h() const { return GetParam() * 3 / 4; }
};

TEST_P(TrackerAtResolution, LeftCentreRight) {
  const struct {
    double cx;
    Position p;
  } cases[] = {{0.15, Position::Left}, {0.5, Position::Centre}, {0.85, Position::Right}};
  for (const auto& c : cases) {
    Truth t;
    const Detection d = detectScene(targetAt(c.cx, 0.5), w(), h(), &t);
    ASSERT_TRUE(d.visible);
    EXPECT_EQ(d.area, t.area);
    EXPECT_EQ(d.bbox, t.bbox);
    EXPECT_NEAR(d.cx, t.cx, 1e-6);
    EXPECT_NEAR(d.cy, t.cy, 1e-6);
    EXPECT_NEAR(d.cx_norm, c.cx, 1.0 / w());
    EXPECT_EQ(statePosition(stateOf(d)), c.p) << "cx " << c.cx;
    EXPECT_NEAR(d.size_measure, t.bbox.height / double(h()), 1e-12);
    EXPECT_NEAR(d.area_norm, t.area / double(w() * h()), 1e-12);
    EXPECT_NEAR(d.bbox_norm.width, t.bbox.width / double(w()), 1e-12);
  }
}

TEST_P(TrackerAtResolution, NearAndFar) {
  const struct {
    double height;
    Size s;
  } cases[] = {{0.15, Size::Small}, {0.3, Size::Small}, {0.5, Size::Medium}, {0.65, Size::Medium},
               {0.8, Size::Large},  {0.95, Size::Large}};
  for (const auto& c : cases) {
    Truth t;
    const Detection d = detectScene(targetAt(0.5, c.height), w(), h(), &t);
    ASSERT_TRUE(d.visible);
    EXPECT_NEAR(d.size_measure, t.bbox.height / double(h()), 1e-12) << c.height;
    if (c.height < 0.9) {
      EXPECT_NEAR(d.size_measure, c.height, 1.5 / h()) << c.height;  // not cut by the image
    }
    EXPECT_EQ(stateOf(d), seenState(Position::Centre, c.s)) << "height " << c.height;
  }
  // Very near: the target overflows the bottom and top of the image; it is large.
  SyntheticScene s = targetAt(0.5, 1.4);
  s.target_bottom = 1.2;
  const Detection d = detectScene(s, w(), h());
  ASSERT_TRUE(d.visible);
  EXPECT_EQ(stateOf(d), seenState(Position::Centre, Size::Large));
}

TEST_P(TrackerAtResolution, PartlyOccludedFromEitherSideKeepsItsSize) {
  for (double height : {0.25, 0.5, 0.8}) {
    const SyntheticScene free = targetAt(0.5, height);
    Truth tf;
    const Detection df = detectScene(free, w(), h(), &tf);
    ASSERT_TRUE(df.visible);
    for (double hidden : {0.3, 0.5, 0.7}) {
      for (int side = 0; side < 2; ++side) {
        // An obstacle, taller than the target, standing in front and hiding `hidden` of its width.
        SyntheticScene s = free;
        SyntheticPatch o;
        o.bgr = s.obstacle;
        const double tw = s.target_width, left = s.target_cx - tw / 2;
        const double ow = hidden * tw + 0.1;  // reaches 0.1 beyond the target's side
        o.rect = side == 0 ? cv::Rect2d(left + hidden * tw - ow, 0.0, ow, 1.0)
                           : cv::Rect2d(left + (1 - hidden) * tw, 0.0, ow, 1.0);
        s.patches.push_back(o);
        Truth t;
        const Detection d = detectScene(s, w(), h(), &t);
        const std::string what = "height " + std::to_string(height) + " hidden " + std::to_string(hidden) +
                                 (side == 0 ? " from the left" : " from the right");
        ASSERT_TRUE(d.visible) << what;
        EXPECT_EQ(d.area, t.area) << what;
        EXPECT_EQ(d.bbox, t.bbox) << what;
        EXPECT_LT(d.area, df.area) << what;
        // The height barely changes (only the rims' curvature once the middle is hidden)...
        EXPECT_NEAR(d.size_measure, df.size_measure, 0.02 * height + 1.0 / h()) << what;
        // ... so the size state is the same as without the obstacle.
        EXPECT_EQ(stateSize(stateOf(d)), stateSize(stateOf(df))) << what;
        // The centroid moves away from the occluder.
        if (side == 0) EXPECT_GT(d.cx, df.cx) << what;
        else EXPECT_LT(d.cx, df.cx) << what;
      }
    }
  }
}

TEST_P(TrackerAtResolution, CutByTheImageBorder) {
  for (double cx : {-0.05, 0.02, 0.98, 1.05}) {
    Truth t;
    const Detection d = detectScene(targetAt(cx, 0.5), w(), h(), &t);
    ASSERT_TRUE(d.visible) << cx;
    EXPECT_EQ(d.area, t.area) << cx;
    EXPECT_EQ(d.bbox, t.bbox) << cx;
    EXPECT_EQ(statePosition(stateOf(d)), cx < 0.5 ? Position::Left : Position::Right);
    EXPECT_EQ(stateSize(stateOf(d)), Size::Medium);
  }
  // A one-pixel-wide sliver at the edge is still found (at any resolution).
  SyntheticScene s = targetAt(0.0, 0.5);
  s.target_cx = -s.target_width / 2 + 1.0 / w();
  s.target_curve = 0;
  Truth t;
  const Detection d = detectScene(s, w(), h(), &t);
  ASSERT_EQ(t.bbox.width, 1);
  ASSERT_TRUE(d.visible);
  EXPECT_EQ(d.bbox, t.bbox);
}

TEST_P(TrackerAtResolution, AbsentTarget) {
  SyntheticScene s;
  s.target_present = false;
  const Detection d = detectScene(s, w(), h());
  EXPECT_FALSE(d.visible);
  EXPECT_EQ(d.area, 0);
  EXPECT_EQ(d.image_width, w());
  EXPECT_EQ(stateOf(d), kStateLostLeft);  // never seen: the default side
}

TEST_P(TrackerAtResolution, NonYellowDistractorsAreNotTakenForIt) {
  const cv::Vec3b distractors[] = {colours::kOrange, colours::kGreen,  colours::kLime,
                                   colours::kWhite,  colours::kPaleYellow, colours::kRed};
  for (const auto& c : distractors) {
    // A large patch of that colour and no target: nothing.
    SyntheticScene s;
    s.target_present = false;
    s.patches.push_back(SyntheticPatch{cv::Rect2d(0.1, 0.2, 0.4, 0.5), c, false});
    EXPECT_FALSE(detectScene(s, w(), h()).visible) << "colour " << cv::Mat(c).t();
    // The same patch beside a smaller target: the target is found, not the patch.
    s = targetAt(0.8, 0.3);
    s.patches.push_back(SyntheticPatch{cv::Rect2d(0.05, 0.2, 0.45, 0.6), c, false});
    Truth t;
    const Detection d = detectScene(s, w(), h(), &t);
    ASSERT_TRUE(d.visible);
    EXPECT_EQ(d.bbox, t.bbox) << "colour " << cv::Mat(c).t();
    EXPECT_EQ(statePosition(stateOf(d)), Position::Right);
  }
  // The floor, the white walls and the blue obstacle alone are not the target either.
  SyntheticScene s;
  s.target_present = false;
  s.patches.push_back(SyntheticPatch{cv::Rect2d(0.2, 0.1, 0.5, 0.8), colours::kBlue, true});
  EXPECT_FALSE(detectScene(s, w(), h()).visible);
}

TEST_P(TrackerAtResolution, LargestYellowBlobWins) {
  SyntheticScene s = targetAt(0.75, 0.6);
  // A smaller yellow patch on the left.
  s.patches.push_back(SyntheticPatch{cv::Rect2d(0.05, 0.4, 0.08, 0.1), s.target, false});
  Truth t;
  const Detection d = detectScene(s, w(), h(), &t);
  ASSERT_TRUE(d.visible);
  EXPECT_GT(d.cx_norm, 0.6);
  // A yellow speck below min_area alone is not the target.
  SyntheticScene speck;
  speck.target_present = false;
  speck.patches.push_back(SyntheticPatch{cv::Rect2d(0.5, 0.5, 0.01, 0.01), s.target, false});
  TrackerConfig c;
  c.min_area = 0.001;
  EXPECT_FALSE(detectScene(speck, w(), h(), nullptr, c).visible);
}

TEST_P(TrackerAtResolution, NoiseAndBrightness) {
  const SyntheticScene base = targetAt(0.3, 0.5);
  Truth t;
  const Detection clean = detectScene(base, w(), h(), &t);
  ASSERT_TRUE(clean.visible);
  for (double noise : {5.0, 10.0, 15.0}) {
    SyntheticScene s = base;
    s.noise_stddev = noise;
    const Detection d = detectScene(s, w(), h());
    ASSERT_TRUE(d.visible) << noise;
    EXPECT_NEAR(d.cx, clean.cx, 0.01 * w()) << noise;
    EXPECT_NEAR(d.size_measure, clean.size_measure, 0.02) << noise;
    EXPECT_EQ(stateOf(d), stateOf(clean)) << noise;
  }
  for (double brightness : {0.4, 0.6, 1.3, 1.6}) {
    SyntheticScene s = base;
    s.brightness = brightness;
    s.noise_stddev = 4;
    const Detection d = detectScene(s, w(), h());
    ASSERT_TRUE(d.visible) << brightness;
    EXPECT_NEAR(d.cx, clean.cx, 0.01 * w()) << brightness;
    EXPECT_NEAR(d.size_measure, clean.size_measure, 0.02) << brightness;
    EXPECT_EQ(stateOf(d), stateOf(clean)) << brightness;
  }
  // Far too dark: below val_min, nothing is found.
  SyntheticScene dark = base;
  dark.brightness = 0.2;
  EXPECT_FALSE(detectScene(dark, w(), h()).visible);
}

TEST_P(TrackerAtResolution, StrayPixelTouchingTheTargetDoesNotMakeItTaller) {
  SyntheticScene s = targetAt(0.5, 0.4);
  s.target_curve = 0;  // flat top and bottom rims: every row of the target is full width
  cv::Mat img, mask;
  renderSyntheticScene(s, w(), h(), img, nullptr, &mask);
  const cv::Rect box = cv::boundingRect(mask);
  // One pixel of the target's colour diagonally below its bottom-left corner (8-connected to it).
  img.at<cv::Vec3b>(box.y + box.height, box.x - 1) = s.target;
  for (int k : {0, 1}) {
    TrackerConfig c;
    c.subsample = k;
    BlobTracker fast(c);
    PlainHsvTracker plain(c);
    for (const Detection& d : {fast.detect(img, Encoding::Bgr8), plain.detect(img, Encoding::Bgr8)}) {
      ASSERT_TRUE(d.visible);
      EXPECT_EQ(d.bbox.height, box.height + 1);  // the box includes it ...
      EXPECT_EQ(d.size_height, box.height);      // ... the size measure does not
      EXPECT_DOUBLE_EQ(d.size_measure, box.height / double(h()));
    }
    c.size_min_row_pixels = 1;  // every row counts: the plain box height
    EXPECT_EQ(BlobTracker(c).detect(img, Encoding::Bgr8).size_height, box.height + 1);
  }
}

TEST(SizeHeight, RowsWithTooFewPixelsAreLeftOutUnlessTheBlobIsNarrow) {
  const int wide[] = {1, 20, 20, 20, 1, 1};
  EXPECT_EQ(sizeHeight(wide, 6, 2), 3);
  EXPECT_EQ(sizeHeight(wide, 6, 1), 6);
  const int inner_gap[] = {20, 1, 20};  // a thin row inside the blob still counts (span)
  EXPECT_EQ(sizeHeight(inner_gap, 3, 2), 3);
  const int narrow[] = {1, 2, 2, 1};  // widest row below 4 x 2: all rows count (a sliver)
  EXPECT_EQ(sizeHeight(narrow, 4, 2), 4);
  const int none[] = {0, 0};
  EXPECT_EQ(sizeHeight(none, 2, 2), 0);
}

TEST_P(TrackerAtResolution, DebugImageIsDrawn) {
  cv::Mat img, out;
  renderSyntheticScene(targetAt(0.5, 0.5), w(), h(), img);
  BlobTracker t;
  const Detection d = t.detect(img, Encoding::Bgr8);
  drawDebugImage(img, Encoding::Bgr8, d, stateOf(d), t, out);
  ASSERT_EQ(out.size(), img.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_GT(cv::norm(out, img, cv::NORM_L1), 0.0);
  // The blob's pixels are tinted magenta.
  const cv::Point c(static_cast<int>(d.cx), static_cast<int>(d.cy));
  EXPECT_EQ(out.at<cv::Vec3b>(c + cv::Point(5, 5)), cv::Vec3b(255, 0, 255));
}

INSTANTIATE_TEST_SUITE_P(Sizes, TrackerAtResolution, ::testing::Values(160, 640));

// ---------------------------------------------------------------------------------------------------------
// Agreement with the plain pipeline

TEST(AgreementWithPlainPipeline, IdenticalAtFullResolution) {
  std::mt19937_64 rng(3), noise(4);
  TrackerConfig c;
  c.subsample = 1;
  c.merge_gap = 0.0;  // the largest piece alone, the mean of its pixels: the plain pipeline's answer
  BlobTracker fast(c);
  PlainHsvTracker plain(c);
  for (int i = 0; i < 300; ++i) {
    SyntheticScene s = randomSyntheticScene(rng);
    if (i % 3 == 0) s.noise_stddev = 10;
    for (const auto& size : {cv::Size(160, 120), cv::Size(333, 251)}) {
      cv::Mat img;
      renderSyntheticScene(s, size.width, size.height, img, &noise);
      expectSame(fast.detect(img, Encoding::Bgr8), plain.detect(img, Encoding::Bgr8),
                 "scene " + std::to_string(i) + " at " + std::to_string(size.width));
    }
  }
}

TEST(AgreementWithPlainPipeline, OneRunPerRowGivesThePlainAnswerWithMergingOn) {
  // The default (pieces merged, rows filled) changes nothing for a blob with one run of the colour per
  // row: every clean synthetic scene whose target is not split. Noisy ones differ only in the centre,
  // where noise left a gap inside a row, by a fraction of a pixel.
  std::mt19937_64 rng(3), noise(4);
  TrackerConfig c;
  c.subsample = 1;
  BlobTracker fast(c);
  PlainHsvTracker plain(c);
  int one_piece = 0;
  for (int i = 0; i < 300; ++i) {
    SyntheticScene s = randomSyntheticScene(rng);
    if (i % 3 == 0) s.noise_stddev = 10;
    cv::Mat img;
    renderSyntheticScene(s, 160, 120, img, &noise);
    const Detection a = fast.detect(img, Encoding::Bgr8), b = plain.detect(img, Encoding::Bgr8);
    if (a.pieces > 1) continue;  // an obstacle in front of the target's middle: merged (test_blob_tracker_pieces)
    // The target's top rows peeking over a lower obstacle, as a line of 3 rows or fewer, are taken for a
    // colour fringe (test_blob_tracker_pieces ThinLinesAndSparseRingsAlongItStayOut).
    if (b.visible && b.bbox.height <= 3) continue;
    ++one_piece;
    const std::string what = "scene " + std::to_string(i);
    EXPECT_EQ(a.visible, b.visible) << what;
    EXPECT_EQ(a.area, b.area) << what;
    EXPECT_EQ(a.bbox, b.bbox) << what;
    EXPECT_DOUBLE_EQ(a.size_measure, b.size_measure) << what;
    EXPECT_NEAR(a.cx, b.cx, s.noise_stddev > 0 ? 0.1 : 1e-9) << what;
    EXPECT_NEAR(a.cy, b.cy, s.noise_stddev > 0 ? 0.1 : 1e-9) << what;
    EXPECT_EQ(stateOf(a), stateOf(b)) << what;
  }
  EXPECT_GT(one_piece, 250);
}

TEST(AgreementWithPlainPipeline, CoarsePassAgreesOnTheState) {
  std::mt19937_64 rng(5), noise(6);
  PlainHsvTracker plain;
  for (int k : {0, 2, 3, 5, 8}) {
    TrackerConfig c;
    c.subsample = k;
    BlobTracker fast(c);
    int n = 0, same_state = 0, flat = 0, same_pixels = 0;
    for (int i = 0; i < 300; ++i) {
      SyntheticScene s = randomSyntheticScene(rng);
      if (i % 3 == 0) s.noise_stddev = 8;
      cv::Mat img;
      renderSyntheticScene(s, 641, 479, img, &noise);  // sizes not divisible by k: partial blocks
      const Detection a = fast.detect(img, Encoding::Bgr8), b = plain.detect(img, Encoding::Bgr8);
      ++n;
      same_state += stateOf(a) == stateOf(b);
      if (s.noise_stddev == 0) {
        // Flat colours: the same pixels unless another yellow blob comes within k pixels.
        ++flat;
        same_pixels += a.area == b.area && a.bbox == b.bbox;
      }
    }
    EXPECT_GE(same_state, 0.98 * n) << "subsample " << k;
    EXPECT_GE(same_pixels, 0.97 * flat) << "subsample " << k;
  }
}

TEST(AgreementWithPlainPipeline, AutomaticSubsample) {
  BlobTracker t;
  EXPECT_EQ(t.subsampleFor(160, 120), 1);
  EXPECT_EQ(t.subsampleFor(320, 240), 2);
  EXPECT_EQ(t.subsampleFor(640, 480), 4);
  EXPECT_EQ(t.subsampleFor(100, 50), 1);
  TrackerConfig c;
  c.subsample = 3;
  EXPECT_EQ(BlobTracker(c).subsampleFor(640, 480), 3);
  EXPECT_EQ(t.minAreaPixels(160, 120), 10);
  EXPECT_EQ(t.minAreaPixels(10, 10), 1);
}
