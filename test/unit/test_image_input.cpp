// Camera images in the encodings drivers deliver: bgr8 / rgb8 taken in place, YUV 4:2:2 (both byte
// orders) and bgra8 / rgba8 converted (the target found as in bgr8), mono, Bayer and the rest refused
// with a message that says why, malformed images refused.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "yamabico_rl/vision/blob_tracker.h"
#include "yamabico_rl/vision/image_input.h"
#include "yamabico_rl/vision/synthetic_scene.h"

using namespace yamabico_rl::vision;

namespace {

cv::Mat scene() {
  SyntheticScene s;
  s.target_cx = 0.3;
  s.target_height = 0.5;
  s.target_width = 0.3;
  s.target_bottom = 0.7;
  cv::Mat bgr;
  renderSyntheticScene(s, 320, 240, bgr);
  return bgr;
}

// BGR -> YUV 4:2:2 (BT.601, studio range, as V4L cameras deliver it); uyvy: U Y0 V Y1, else Y0 U Y1 V.
std::vector<uint8_t> toYuv422(const cv::Mat& bgr, bool uyvy) {
  std::vector<uint8_t> out(static_cast<size_t>(bgr.cols) * bgr.rows * 2);
  auto clamp = [](double v) { return static_cast<uint8_t>(std::min(255.0, std::max(0.0, std::round(v)))); };
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; x += 2) {
      double yy[2], u = 0, v = 0;
      for (int i = 0; i < 2; ++i) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x + i);
        const double b = p[0], g = p[1], r = p[2];
        yy[i] = 16 + 0.257 * r + 0.504 * g + 0.098 * b;
        u += 0.5 * (128 - 0.148 * r - 0.291 * g + 0.439 * b);
        v += 0.5 * (128 + 0.439 * r - 0.368 * g - 0.071 * b);
      }
      uint8_t* o = &out[(static_cast<size_t>(y) * bgr.cols + x) * 2];
      if (uyvy) {
        o[0] = clamp(u), o[1] = clamp(yy[0]), o[2] = clamp(v), o[3] = clamp(yy[1]);
      } else {
        o[0] = clamp(yy[0]), o[1] = clamp(u), o[2] = clamp(yy[1]), o[3] = clamp(v);
      }
    }
  }
  return out;
}

void expectRefused(const std::string& encoding, const std::string& words) {
  std::vector<uint8_t> data(320 * 240 * 8, 0);
  cv::Mat scratch;
  try {
    toTrackerImage(data.data(), data.size(), 320, 240, 320 * 2, encoding, scratch);
    FAIL() << encoding << " accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'" + encoding + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(words), std::string::npos) << m;
    EXPECT_NE(m.find("bgr8"), std::string::npos) << m;  // says what is taken
  }
}

}  // namespace

TEST(ImageInput, Bgr8AndRgb8AreTakenInPlace) {
  const cv::Mat bgr = scene();
  cv::Mat scratch;
  const TrackerImage a = toTrackerImage(bgr.data, bgr.total() * 3, 320, 240, bgr.step, "bgr8", scratch);
  EXPECT_EQ(a.image.data, bgr.data);
  EXPECT_FALSE(a.converted);
  EXPECT_EQ(a.encoding, Encoding::Bgr8);
  const TrackerImage b = toTrackerImage(bgr.data, bgr.total() * 3, 320, 240, bgr.step, "rgb8", scratch);
  EXPECT_EQ(b.encoding, Encoding::Rgb8);
  EXPECT_FALSE(isConvertedEncoding("bgr8"));
  EXPECT_TRUE(isConvertedEncoding("yuv422"));
  EXPECT_FALSE(isConvertedEncoding("mono8"));
}

TEST(ImageInput, Yuv422BothByteOrdersAreConvertedAndTheTargetFound) {
  const cv::Mat bgr = scene();
  BlobTracker tracker;
  const Detection ref = tracker.detect(bgr, Encoding::Bgr8);
  ASSERT_TRUE(ref.visible);
  for (const char* enc : {"yuv422", "uyvy", "yuv422_yuy2", "yuyv"}) {
    const bool uyvy = std::string(enc) == "yuv422" || std::string(enc) == "uyvy";
    const std::vector<uint8_t> yuv = toYuv422(bgr, uyvy);
    cv::Mat scratch;
    const TrackerImage t = toTrackerImage(yuv.data(), yuv.size(), 320, 240, 640, enc, scratch);
    ASSERT_TRUE(t.converted) << enc;
    ASSERT_EQ(t.image.type(), CV_8UC3);
    const Detection d = tracker.detect(t.image, t.encoding);
    ASSERT_TRUE(d.visible) << enc;
    EXPECT_NEAR(d.cx, ref.cx, 1.0) << enc;
    EXPECT_NEAR(d.size_measure, ref.size_measure, 2.0 / 240) << enc;
    EXPECT_NEAR(d.area, ref.area, 0.03 * ref.area) << enc;
  }
  // The wrong byte order is not the same picture: the target is not where it was.
  const std::vector<uint8_t> yuyv = toYuv422(bgr, false);
  cv::Mat scratch;
  const Detection wrong = tracker.detect(toTrackerImage(yuyv.data(), yuyv.size(), 320, 240, 640, "yuv422", scratch).image,
                                         Encoding::Bgr8);
  EXPECT_FALSE(wrong.visible && std::fabs(wrong.cx - ref.cx) < 1.0 && std::fabs(wrong.area - ref.area) < 0.03 * ref.area);
}

TEST(ImageInput, Bgra8AndRgba8LoseTheirAlpha) {
  const cv::Mat bgr = scene();
  BlobTracker tracker;
  const Detection ref = tracker.detect(bgr, Encoding::Bgr8);
  cv::Mat bgra, rgba, scratch;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  for (const auto& [m, enc] : {std::make_pair(bgra, "bgra8"), std::make_pair(rgba, "rgba8")}) {
    const TrackerImage t = toTrackerImage(m.data, m.total() * 4, 320, 240, m.step, enc, scratch);
    const Detection d = tracker.detect(t.image, t.encoding);
    EXPECT_EQ(d.area, ref.area) << enc;
    EXPECT_EQ(d.bbox, ref.bbox) << enc;
  }
}

TEST(ImageInput, MonoBayerAndOthersAreRefusedSayingWhy) {
  expectRefused("mono8", "has no colour");
  expectRefused("mono16", "has no colour");
  expectRefused("bayer_rggb8", "debayer it first");
  expectRefused("bayer_grbg16", "debayer it first");
  expectRefused("bgr16", "unsupported image encoding");
  expectRefused("32FC1", "unsupported image encoding");
  expectRefused("BGR8", "unsupported image encoding");
}

TEST(ImageInput, MalformedImagesAreRefused) {
  std::vector<uint8_t> data(320 * 240 * 3, 0);
  cv::Mat scratch;
  EXPECT_THROW(toTrackerImage(data.data(), data.size() / 2, 320, 240, 960, "bgr8", scratch), std::invalid_argument);
  EXPECT_THROW(toTrackerImage(data.data(), data.size(), 320, 240, 900, "bgr8", scratch), std::invalid_argument);
  EXPECT_THROW(toTrackerImage(data.data(), data.size(), 0, 240, 960, "bgr8", scratch), std::invalid_argument);
  EXPECT_THROW(toTrackerImage(data.data(), data.size(), 319, 240, 638, "yuyv", scratch), std::invalid_argument);
  EXPECT_THROW(toTrackerImage(nullptr, 0, 320, 240, 960, "bgr8", scratch), std::invalid_argument);
}
