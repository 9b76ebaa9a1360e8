// One target from its pieces, on hand-made images of what a real camera shows: a highlight stripe
// splitting the target, an occluder band across it, both at once, the target at the image edge with
// blur and JPEG, and the yellow objects that must stay out (a second object elsewhere, a farther
// target beside it, a thin line along its edge, a sparse ring under it). Each case also shows what
// the plain pipeline (the largest blob) answers.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/synthetic_scene.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

namespace {

const cv::Vec3b kHighlight{235, 245, 250};  // bright, unsaturated (saturation 15): not the target's colour

struct Truth {
  double cx = 0, cy = 0;
  cv::Rect bbox;
  int area = 0;
};

Truth truthOf(const cv::Mat& mask) {
  Truth t;
  const cv::Moments m = cv::moments(mask, true);
  t.area = static_cast<int>(m.m00);
  if (t.area > 0) {
    t.cx = m.m10 / m.m00;
    t.cy = m.m01 / m.m00;
    t.bbox = cv::boundingRect(mask);
  }
  return t;
}

SyntheticScene targetAt(double cx, double height) {
  SyntheticScene s;
  s.target_cx = cx;
  s.target_height = height;
  s.target_width = 0.6 * height;
  s.target_bottom = std::min(1.2, 0.45 + 0.5 * height);
  return s;
}

// Normalised rows of the target's silhouette: top (inclusive) and bottom (exclusive).
double topOf(const SyntheticScene& s) { return s.target_bottom - s.target_height; }

// A vertical stripe in front of the target over its rows, at `offset` (fraction of its width from its
// centre) and `width` (fraction of its width).
SyntheticPatch stripe(const SyntheticScene& s, double offset, double width, cv::Vec3b colour = kHighlight) {
  const double w = width * s.target_width, x = s.target_cx + offset * s.target_width - w / 2;
  return SyntheticPatch{cv::Rect2d(x, topOf(s) - 0.01, w, s.target_height + 0.02), colour, true};
}

// A horizontal band in front of the target across the whole image, at `at` (fraction of its height from
// its top) and `thickness` (fraction of its height).
SyntheticPatch band(const SyntheticScene& s, double at, double thickness, cv::Vec3b colour = colours::kBlue) {
  const double h = thickness * s.target_height, y = topOf(s) + at * s.target_height - h / 2;
  return SyntheticPatch{cv::Rect2d(0.0, y, 1.0, h), colour, true};
}

struct Rendered {
  cv::Mat image, mask;
  Truth truth;
};

Rendered render(const SyntheticScene& s, int w, int h) {
  Rendered r;
  renderSyntheticScene(s, w, h, r.image, nullptr, &r.mask);
  r.truth = truthOf(r.mask);
  return r;
}

int stateOf(const Detection& d) {
  VisionState vs;
  return vs.update(d.visible, d.cx_norm, d.size_measure);
}

class Pieces : public ::testing::TestWithParam<int> {
 protected:
  int w() const { return GetParam(); }
  int h() const { return GetParam() * 3 / 4; }
  Detection fast(const cv::Mat& img, TrackerConfig c = TrackerConfig()) {
    return BlobTracker(c).detect(img, Encoding::Bgr8);
  }
  Detection plain(const cv::Mat& img) { return PlainHsvTracker().detect(img, Encoding::Bgr8); }
};

}  // namespace

TEST_P(Pieces, HighlightStripeSplitsTheTargetAndTheCentreStays) {
  for (double height : {0.3, 0.5, 0.8}) {
    const SyntheticScene clean = targetAt(0.45, height);
    const Rendered c = render(clean, w(), h());
    const Detection dc = fast(c.image);
    ASSERT_TRUE(dc.visible);
    ASSERT_EQ(dc.pieces, 1);
    for (double offset : {-0.3, 0.15}) {
      for (double width : {0.06, 0.15}) {
        SyntheticScene s = clean;
        s.patches.push_back(stripe(s, offset, width));
        const Rendered r = render(s, w(), h());
        const std::string what = "height " + std::to_string(height) + " offset " + std::to_string(offset) +
                                 " width " + std::to_string(width);
        const Detection d = fast(r.image);
        ASSERT_TRUE(d.visible) << what;
        EXPECT_EQ(d.pieces, 2) << what;
        // The rows filled across the stripe: the centre of the whole target, not of its larger half.
        EXPECT_NEAR(d.cx, c.truth.cx, 0.5) << what;
        EXPECT_EQ(d.bbox, c.truth.bbox) << what;
        EXPECT_DOUBLE_EQ(d.size_measure, dc.size_measure) << what;
        EXPECT_EQ(stateOf(d), stateOf(dc)) << what;
        EXPECT_LT(d.area, c.truth.area) << what;  // the stripe's pixels are not the colour
        // The plain pipeline keeps the larger half: its centre is off by a good part of the target's
        // width (at least a twentieth).
        const Detection p = plain(r.image);
        EXPECT_GT(std::fabs(p.cx - c.truth.cx), 0.05 * c.truth.bbox.width) << what;
      }
    }
  }
}

TEST_P(Pieces, OccluderBandSplitsItIntoTopAndBottomAndTheSizeStays) {
  for (double height : {0.5, 0.6, 0.8}) {
    const SyntheticScene clean = targetAt(0.55, height);
    const Detection dc = fast(render(clean, w(), h()).image);
    ASSERT_TRUE(dc.visible);
    for (double at : {0.35, 0.5, 0.65}) {
      for (double thickness : {0.08, 0.2, 0.25}) {
        SyntheticScene s = clean;
        s.patches.push_back(band(s, at, thickness));
        const Rendered r = render(s, w(), h());
        const std::string what = "height " + std::to_string(height) + " band at " + std::to_string(at) +
                                 " thickness " + std::to_string(thickness);
        const Detection d = fast(r.image);
        ASSERT_TRUE(d.visible) << what;
        EXPECT_EQ(d.pieces, 2) << what;
        EXPECT_DOUBLE_EQ(d.size_measure, dc.size_measure) << what;  // top to bottom, across the band
        EXPECT_EQ(d.bbox, dc.bbox) << what;
        EXPECT_NEAR(d.cx, dc.cx, 0.5) << what;
        EXPECT_EQ(stateOf(d), stateOf(dc)) << what;
        // The plain pipeline keeps one piece; with the band across the middle a medium (or large)
        // target becomes small (or medium).
        const Detection p = plain(r.image);
        EXPECT_LT(p.size_measure, 0.8 * dc.size_measure) << what;
        if (at == 0.5) {
          EXPECT_NE(stateOf(p), stateOf(dc)) << what;
        }
      }
    }
  }
}

TEST_P(Pieces, BandAndHighlightTogetherGiveFourPiecesOfOneTarget) {
  // Also a short top above the band, split by a broad highlight: its halves are farther apart than its
  // own height allows, but together they lie on the bottom part.
  const struct {
    double at, thickness, offset, width;
  } cases[] = {{0.5, 0.15, 0.1, 0.1}, {0.3, 0.12, -0.2, 0.2}, {0.7, 0.1, 0.25, 0.15}};
  for (const auto& k : cases) {
    const SyntheticScene clean = targetAt(0.5, 0.6);
    const Rendered c = render(clean, w(), h());
    const Detection dc = fast(c.image);
    SyntheticScene s = clean;
    s.patches.push_back(stripe(s, k.offset, k.width));
    s.patches.push_back(band(s, k.at, k.thickness));
    const Detection d = fast(render(s, w(), h()).image);
    const std::string what = "band at " + std::to_string(k.at) + ", stripe at " + std::to_string(k.offset);
    ASSERT_TRUE(d.visible) << what;
    EXPECT_EQ(d.pieces, 4) << what;
    EXPECT_DOUBLE_EQ(d.size_measure, dc.size_measure) << what;
    EXPECT_NEAR(d.cx, c.truth.cx, 1.0) << what;
    EXPECT_EQ(stateOf(d), stateOf(dc)) << what;
  }
}

TEST_P(Pieces, AtTheImageEdgeWithBlurAndJpegTheCentreHolds) {
  // The target cut by the left or right edge, a highlight near the border splitting off a sliver,
  // blurred and JPEG-compressed: the sliver is taken with the rest.
  for (int side = 0; side < 2; ++side) {
    SyntheticScene clean = targetAt(0.0, 0.6);
    clean.target_cx = side == 0 ? -0.1 * clean.target_width : 1.0 + 0.1 * clean.target_width;
    const Rendered c = render(clean, w(), h());
    SyntheticScene s = clean;
    // In view: 40 % of its width (the side away from the border the centre is beyond); the stripe
    // leaves a sliver of a tenth of the width at the border.
    s.patches.push_back(stripe(s, side == 0 ? 0.23 : -0.23, 0.06));
    Rendered r = render(s, w(), h());
    cv::GaussianBlur(r.image, r.image, cv::Size(0, 0), 0.8 * w() / 320.0);
    std::vector<uchar> jpeg;
    cv::imencode(".jpg", r.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 50});
    const cv::Mat img = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    const Detection d = fast(img);
    const std::string what = side == 0 ? "left edge" : "right edge";
    ASSERT_TRUE(d.visible) << what;
    EXPECT_GE(d.pieces, 2) << what;
    EXPECT_NEAR(d.cx, c.truth.cx, 0.01 * w()) << what;
    // JPEG's chroma, at half the resolution, spreads the colour by a pixel or two up and down.
    EXPECT_NEAR(d.size_measure, c.truth.bbox.height / double(h()), 0.03 + 1.0 / h()) << what;
    // The plain pipeline loses the sliver (and the stripe) at the border: its centre moves inwards.
    const Detection p = plain(img);
    EXPECT_GT(std::fabs(p.cx - c.truth.cx), 0.02 * w()) << what;
  }
}

TEST_P(Pieces, ASecondYellowObjectElsewhereIsNotMergedIn) {
  const SyntheticScene clean = targetAt(0.3, 0.5);
  const Rendered c = render(clean, w(), h());
  // A yellow box, a fifth of the target's area, half the target's height away beside it; and one
  // above it on the wall, well clear.
  for (const cv::Rect2d& box : {cv::Rect2d(0.3 + 0.15 + 0.25, 0.55, 0.1, 0.15), cv::Rect2d(0.25, 0.02, 0.1, 0.1)}) {
    SyntheticScene s = clean;
    s.patches.push_back(SyntheticPatch{box, s.target, false});
    const Detection d = fast(render(s, w(), h()).image);
    ASSERT_TRUE(d.visible);
    EXPECT_EQ(d.pieces, 1);
    EXPECT_EQ(d.area, c.truth.area);
    EXPECT_EQ(d.bbox, c.truth.bbox);
  }
  // A second, farther target beside it (half as tall): it shares too few of the near one's rows.
  SyntheticScene two = clean;
  two.patches.clear();
  const double h2 = 0.25, w2 = 0.15;
  two.patches.push_back(SyntheticPatch{cv::Rect2d(0.3 + 0.15 + 0.05, 0.45 + 0.5 * h2 - h2, w2, h2), two.target, false});
  const Detection d2 = fast(render(two, w(), h()).image);
  ASSERT_TRUE(d2.visible);
  EXPECT_EQ(d2.pieces, 1);
  EXPECT_EQ(d2.bbox, c.truth.bbox);
  // A target split by a highlight beside a yellow object larger than either half: the plain pipeline
  // takes the object, the tracker the target.
  SyntheticScene split = clean;
  split.patches.push_back(stripe(split, 0.0, 0.1));
  split.patches.push_back(SyntheticPatch{cv::Rect2d(0.65, 0.45, 0.3, 0.3), split.target, false});
  const Rendered rs = render(split, w(), h());
  const Detection d3 = fast(rs.image);
  ASSERT_TRUE(d3.visible);
  EXPECT_EQ(d3.pieces, 2);
  EXPECT_NEAR(d3.cx, c.truth.cx, 0.5);
  EXPECT_GT(plain(rs.image).cx_norm, 0.7);
}

TEST_P(Pieces, ThinLinesAndSparseRingsAlongItStayOut) {
  const SyntheticScene clean = targetAt(0.5, 0.5);
  const Rendered c = render(clean, w(), h());
  const double px = 1.0 / h();
  // A two-row line of the colour three rows under the target (JPEG ringing, a colour fringe).
  SyntheticScene line = clean;
  line.patches.push_back(SyntheticPatch{
      cv::Rect2d(clean.target_cx - 0.1, (c.truth.bbox.y + c.truth.bbox.height + 3) * px, 0.2, 2 * px),
      clean.target, false});
  const Detection dl = fast(render(line, w(), h()).image);
  ASSERT_TRUE(dl.visible);
  EXPECT_EQ(dl.pieces, 1);
  EXPECT_EQ(dl.bbox, c.truth.bbox);
  // A ring of the colour under it, one pixel thick (a fringe around an object of other colours), more
  // than a coarse block (4 px at 640x480) away, so it is a piece of its own.
  cv::Mat img = c.image.clone();
  const cv::Rect under(c.truth.bbox.x + c.truth.bbox.width / 8, c.truth.bbox.y + c.truth.bbox.height + 8,
                       3 * c.truth.bbox.width / 4, std::max(8, h() / 10));
  cv::rectangle(img, under, cv::Scalar(0, 220, 240), 1);
  const Detection dr = fast(img);
  ASSERT_TRUE(dr.visible);
  EXPECT_EQ(dr.pieces, 1);
  EXPECT_EQ(dr.bbox, c.truth.bbox);
}

TEST_P(Pieces, MergeGapZeroKeepsTheLargestPieceAsThePlainPipelineDoes) {
  SyntheticScene s = targetAt(0.5, 0.5);
  s.patches.push_back(stripe(s, 0.2, 0.1));
  const cv::Mat img = render(s, w(), h()).image;
  TrackerConfig c;
  c.merge_gap = 0.0;
  const Detection d = fast(img, c), p = plain(img);
  ASSERT_TRUE(d.visible);
  EXPECT_EQ(d.pieces, 1);
  EXPECT_EQ(d.area, p.area);
  EXPECT_EQ(d.bbox, p.bbox);
  EXPECT_NEAR(d.cx, p.cx, 1e-9);
  EXPECT_EQ(fast(img).pieces, 2);
}

INSTANTIATE_TEST_SUITE_P(Sizes, Pieces, ::testing::Values(160, 320, 640));
