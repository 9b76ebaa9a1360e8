// The target's edges as a camera shows them, on hand-made images: a highlight stripe between the target's
// colour and the image border (the rows carried to the border: highlight_edge.h) against a cream wall
// beside a target that ends before the border (not carried), and the rows JPEG's half-resolution colour
// bleeds into above and below the target (taken off by the luma step: luma_edge.h). Each case also shows
// what the plain pipeline (colour box, largest blob) answers.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/highlight_edge.h"
#include "yamabico_rl/vision/luma_edge.h"
#include "yamabico_rl/vision/synthetic_scene.h"

using namespace yamabico_rl;
using namespace yamabico_rl::vision;

namespace {

const cv::Vec3b kWall{230, 232, 235};     // a white wall (BGR)
const cv::Vec3b kCream{200, 235, 245};    // cream: pale and bright, saturation 47 (not the target's colour)
const cv::Vec3b kFloor{90, 100, 110};     // grey floor
const cv::Vec3b kYellow{0, 200, 225};     // the target's paint
const cv::Vec3b kStripe{235, 250, 252};   // a lamp's highlight: bright, unsaturated
const cv::Vec3b kDark{120, 60, 40};       // a dark blue obstacle

/** A scene: wall above `horizon`, floor below, the target a box [x0, x1] x [y0, y1] (inclusive). */
cv::Mat room(int w, int h, int horizon) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(kWall[0], kWall[1], kWall[2]));
  img.rowRange(horizon, h).setTo(cv::Scalar(kFloor[0], kFloor[1], kFloor[2]));
  return img;
}
void box(cv::Mat& img, int x0, int y0, int x1, int y1, cv::Vec3b c) {
  img(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)).setTo(cv::Scalar(c[0], c[1], c[2]));
}
/** Mean column (pixel centres) of a box's pixels, the truth of a box-shaped target. */
double boxCx(int x0, int x1) { return 0.5 * (x0 + x1); }

Detection fast(const cv::Mat& img) { return BlobTracker().detect(img, Encoding::Bgr8); }
Detection plain(const cv::Mat& img) { return PlainHsvTracker().detect(img, Encoding::Bgr8); }

class Sizes : public ::testing::TestWithParam<int> {
 protected:
  int w() const { return GetParam(); }
  int h() const { return GetParam() * 3 / 4; }
  int px(double f) const { return static_cast<int>(std::lround(f * w())); }
  int py(double f) const { return static_cast<int>(std::lround(f * h())); }
};

}  // namespace

// A target cut by the right (or left) border, the lamp's stripe between its colour and the border on
// its middle rows; on its top and bottom rows (where the stripe fades out) the colour reaches the border.
TEST_P(Sizes, HighlightStripeAtTheBorderIsTheTargetsSurface) {
  for (bool right : {true, false}) {
    for (double stripe : {0.04, 0.1}) {
      cv::Mat img = room(w(), h(), py(0.4));
      const int x0 = right ? px(0.7) : 0, x1 = right ? w() - 1 : px(0.3) - 1, y0 = py(0.2), y1 = py(0.8);
      box(img, x0, y0, x1, y1, kYellow);
      const int sw = std::max(2, px(stripe)), fade = std::max(2, py(0.03));
      const int s0 = right ? w() - sw : 0, s1 = right ? w() - 1 : sw - 1;
      box(img, s0, y0 + fade, s1, y1 - fade, kStripe);
      const std::string what = std::string(right ? "right" : "left") + " stripe " + std::to_string(stripe);
      const Detection d = fast(img), p = plain(img);
      ASSERT_TRUE(d.visible) << what;
      // The whole box is the target: the stripe's rows are carried to the border.
      EXPECT_NEAR(d.cx, boxCx(x0, x1), 0.05) << what;
      EXPECT_EQ(d.size_height, y1 - y0 + 1) << what;
      EXPECT_LT(d.area, (x1 - x0 + 1) * (y1 - y0 + 1)) << what;  // area stays the colour's pixels
      // The colour alone puts the centre inwards, by about half the stripe's width.
      EXPECT_GT(std::fabs(p.cx - boxCx(x0, x1)), 0.3 * sw) << what;
    }
  }
}

// A stripe ending at the target's own top (the wall above it) is not carried, even when the target is cut
// by the image's top there: those rows cannot be told from the rim's arc or a slanting side beside the
// wall (a limit: the centre then stays inwards, as the plain pipeline's).
TEST_P(Sizes, StripeOpenAtTheTargetsTopIsNotCarried) {
  for (int y0 : {0, py(0.2)}) {
    cv::Mat img = room(w(), h(), py(0.4));
    const int x0 = px(0.7), x1 = w() - 1, y1 = py(0.8);
    box(img, x0, y0, x1, y1, kYellow);
    const int sw = px(0.08);
    box(img, w() - sw, y0, w() - 1, py(0.6), kStripe);
    const Detection d = fast(img), p = plain(img);
    ASSERT_TRUE(d.visible);
    EXPECT_DOUBLE_EQ(d.cx, p.cx) << "top " << y0;
  }
}

// A target that ends before the right border, a cream wall (pale and bright, as a stripe is) between it
// and the border above the horizon, the floor below: its colour never reaches the border, so nothing is
// carried and the tracker answers what the plain pipeline does.
TEST_P(Sizes, CreamWallAtTheBorderIsNotMergedIn) {
  for (cv::Vec3b wall : {kCream, kWall, kStripe}) {
    for (int horizon : {py(0.5), py(0.9)}) {  // the floor beside the target's lower part, or none
      cv::Mat img = room(w(), h(), horizon);
      box(img, px(0.9), 0, w() - 1, horizon - 1, wall);
      const int x0 = px(0.65), x1 = px(0.9) - 1, y0 = py(0.2), y1 = py(0.8);
      box(img, x0, y0, x1, y1, kYellow);
      const Detection d = fast(img), p = plain(img);
      ASSERT_TRUE(d.visible);
      EXPECT_NEAR(d.cx, boxCx(x0, x1), 0.05);
      EXPECT_DOUBLE_EQ(d.cx, p.cx);
      EXPECT_EQ(d.bbox, p.bbox);
    }
  }
}

// A target cut by the border with a dark obstacle (not a highlight) between its colour and the border on
// some rows: not carried across (the obstacle hides the target; it is not as bright as the colour).
TEST_P(Sizes, DarkOccluderAtTheBorderIsNotCarriedAcross) {
  cv::Mat img = room(w(), h(), py(0.4));
  const int x0 = px(0.7), y0 = py(0.2), y1 = py(0.8);
  box(img, x0, y0, w() - 1, y1, kYellow);
  const int ow = px(0.08);
  box(img, w() - ow, py(0.3), w() - 1, py(0.7), kDark);
  const Detection d = fast(img), p = plain(img);
  ASSERT_TRUE(d.visible);
  EXPECT_DOUBLE_EQ(d.cx, p.cx);
}

// The function itself: a stripe touching nothing of the colour at the border (all rows short of it) is
// left alone, and so is one with the colour at the border below it only; closed above too, it is carried.
TEST(HighlightEdge, CarriesOnlyNextToRowsReachingTheBorder) {
  const int w = 100, h = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(kStripe[0], kStripe[1], kStripe[2]));
  box(img, 50, 10, 89, 49, kYellow);
  std::vector<int> count(h, 0), x0(h, 0), x1(h, 0);
  for (int y = 10; y <= 49; ++y) {
    count[y] = 40;
    x0[y] = 50;
    x1[y] = 89;
  }
  TargetRows rows{10, 49, count.data(), x0.data(), x1.data()};
  EXPECT_EQ(carryAcrossBorderHighlight(img, rows), 0);
  EXPECT_EQ(x1[30], 89);
  // The colour reaches the border on the bottom rows: the stripe's rows are open above (the blob's top).
  for (int y = 45; y <= 49; ++y) x1[y] = w - 1;
  box(img, 90, 45, 99, 49, kYellow);
  EXPECT_EQ(carryAcrossBorderHighlight(img, rows), 0);
  // ... and on the top rows: closed above and below, carried.
  for (int y = 10; y <= 14; ++y) x1[y] = w - 1;
  box(img, 90, 10, 99, 14, kYellow);
  EXPECT_EQ(carryAcrossBorderHighlight(img, rows), 30);
  EXPECT_EQ(x1[15], w - 1);
  EXPECT_EQ(x1[44], w - 1);
  EXPECT_EQ(x0[30], 50);
  // A lone row of the colour at the border (a noise pixel in the stripe) does not close it.
  for (int y = 10; y <= 14; ++y) x1[y] = 89;
  x1[12] = w - 1;
  for (int y = 15; y <= 44; ++y) x1[y] = 89;
  EXPECT_EQ(carryAcrossBorderHighlight(img, rows), 0);
  // A gap wider than max_gap of the target's height is not a stripe on it.
  for (int y = 10; y <= 14; ++y) x1[y] = w - 1;
  for (int y = 15; y <= 44; ++y) x1[y] = 60;
  EXPECT_EQ(carryAcrossBorderHighlight(img, rows), 0);
}

// Two rows above and below the target whose colour passes the box (JPEG's colour spread from it) but
// whose brightness is the wall's and the floor's: the size is the target's, not the colour's.
TEST_P(Sizes, ColourBleedingIntoWallAndFloorDoesNotCountForTheSize) {
  cv::Mat img = room(w(), h(), py(0.5));
  const int x0 = px(0.4), x1 = px(0.6), y0 = py(0.3), y1 = py(0.7);
  box(img, x0, y0, x1, y1, kYellow);
  box(img, x0, y0 - 2, x1, y0 - 1, cv::Vec3b(110, 235, 250));  // wall luma, yellow hue: in the box
  box(img, x0, y1 + 1, x1, y1 + 2, cv::Vec3b(10, 95, 110));    // floor luma, yellow hue: in the box
  const Detection d = fast(img), p = plain(img);
  ASSERT_TRUE(d.visible);
  EXPECT_EQ(d.size_height, y1 - y0 + 1);
  EXPECT_EQ(p.size_height, y1 - y0 + 5);
  EXPECT_EQ(d.bbox, p.bbox);  // the box stays the colour's
}

// The same on a rendered target through JPEG with 4:2:0 chroma at 160x120 (the failure seen on the
// camera-like images): the size within 3 % of the height of the truth, as the benchmark judges it.
TEST(LumaEdge, JpegChromaAt160x120) {
  int worse = 0, checked = 0;
  for (double height : {0.3, 0.45, 0.6}) {
    for (double cx : {0.3, 0.5, 0.7}) {
      SyntheticScene s;
      s.target_cx = cx;
      s.target_height = height;
      s.target_width = 0.6 * height;
      s.target_bottom = 0.45 + 0.5 * height;
      cv::Mat clean, mask;
      renderSyntheticScene(s, 160, 120, clean, nullptr, &mask);
      const cv::Rect truth = cv::boundingRect(mask);
      std::vector<uchar> bytes;
      cv::imencode(".jpg", clean, bytes, {cv::IMWRITE_JPEG_QUALITY, 50});
      const cv::Mat img = cv::imdecode(bytes, cv::IMREAD_COLOR);
      const Detection d = fast(img), p = plain(img);
      const std::string what = "height " + std::to_string(height) + " cx " + std::to_string(cx);
      ASSERT_TRUE(d.visible) << what;
      EXPECT_LE(std::abs(d.size_height - truth.height), 3) << what << " plain " << p.size_height;
      worse += std::abs(p.size_height - truth.height) > std::abs(d.size_height - truth.height);
      ++checked;
    }
  }
  EXPECT_GT(worse, checked / 2);  // the colour alone is further off on most
}

// A band of another colour across the target just inside its top: the target's own brightness cannot be
// read there, so nothing is taken off; and the simulator's flat target keeps every row.
TEST(LumaEdge, LeavesTheRowsWhereItCannotTell) {
  const int w = 160, h = 120;
  cv::Mat img = room(w, h, 60);
  box(img, 60, 30, 100, 90, kYellow);
  box(img, 55, 36, 105, 42, kDark);
  std::vector<int> count(h, 0), x0(h, 0), x1(h, 0);
  for (int y = 30; y <= 90; ++y) {
    if (y >= 36 && y <= 42) continue;
    count[y] = 41;
    x0[y] = 60;
    x1[y] = 100;
  }
  const HsvThreshold colour{TrackerConfig()};
  const TargetRows rows{30, 90, count.data(), x0.data(), x1.data()};
  const RowRange r = lumaSizeRows(img, Encoding::Bgr8, colour, rows, RowRange{30, 90});
  EXPECT_EQ(r.top, 30);
  EXPECT_EQ(r.bottom, 90);
  // The same target in rgb8: the same rows.
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  const RowRange q = lumaSizeRows(rgb, Encoding::Rgb8, colour, rows, RowRange{30, 90});
  EXPECT_EQ(q.top, 30);
  EXPECT_EQ(q.bottom, 90);
}

INSTANTIATE_TEST_SUITE_P(Widths, Sizes, ::testing::Values(160, 320, 640));
