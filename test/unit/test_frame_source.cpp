// Camera frames from a folder of images, one image, a video file and a device that is not there: the
// order, the end (loop off) and the start again (loop on), and the messages when a source cannot be
// opened.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "yamabico_rl/camera/frame_source.h"

using namespace yamabico_rl::camera;

namespace {

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/yamabico_frames_XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() { std::system(("rm -rf " + path_).c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

cv::Mat frame(int i) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 20, 30)); }

std::string errorOf(const FrameSourceOptions& o) {
  try {
    FrameSource s(o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FrameSource, ClassifiesSources) {
  TempDir d;
  EXPECT_EQ(classifySource("/dev/video0"), SourceKind::Device);
  EXPECT_EQ(classifySource("2"), SourceKind::Device);
  EXPECT_EQ(classifySource(d.path()), SourceKind::Folder);
  EXPECT_EQ(classifySource("a/b/frame.PNG"), SourceKind::Image);
  EXPECT_EQ(classifySource("run.avi"), SourceKind::VideoFile);
  EXPECT_TRUE(isImageFile("x.jpeg"));
  EXPECT_FALSE(isImageFile("x.png.txt"));
  EXPECT_FALSE(isImageFile("dir.png/x"));
}

TEST(FrameSource, AFolderInNameOrderThenTheEndOrTheStartAgain) {
  TempDir d;
  for (int i : {2, 0, 1}) ASSERT_TRUE(cv::imwrite(d.path() + "/f" + std::to_string(i) + ".png", frame(i)));
  std::ofstream(d.path() + "/notes.txt") << "not a frame";
  FrameSourceOptions o;
  o.source = d.path();
  o.loop = false;
  FrameSource s(o);
  EXPECT_EQ(s.kind(), SourceKind::Folder);
  ASSERT_EQ(s.files().size(), 3u);
  cv::Mat f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(s.read(f), FrameSource::Read::Frame) << i;
    EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 10 * i) << i;
  }
  EXPECT_EQ(s.read(f), FrameSource::Read::End);
  EXPECT_EQ(s.read(f), FrameSource::Read::End);
  EXPECT_EQ(s.framesRead(), 3);
  EXPECT_EQ(s.width(), 64);
  EXPECT_NE(s.describe().find("3 images"), std::string::npos) << s.describe();
  o.loop = true;
  FrameSource again(o);
  for (int i = 0; i < 7; ++i) {
    ASSERT_EQ(again.read(f), FrameSource::Read::Frame);
    EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 10 * (i % 3));
  }
  // A file that cannot be read is a failure, and the next one is read.
  std::ofstream(d.path() + "/f1.png") << "broken";
  FrameSource broken(o);
  EXPECT_EQ(broken.read(f), FrameSource::Read::Frame);
  EXPECT_EQ(broken.read(f), FrameSource::Read::Failed);
  EXPECT_NE(broken.lastError().find("f1.png"), std::string::npos);
  EXPECT_EQ(broken.read(f), FrameSource::Read::Frame);
  EXPECT_EQ(broken.failures(), 1);
}

TEST(FrameSource, OneImageEveryTimeOrOnce) {
  TempDir d;
  const std::string file = d.path() + "/still.png";
  ASSERT_TRUE(cv::imwrite(file, frame(3)));
  FrameSourceOptions o;
  o.source = file;
  FrameSource s(o);
  cv::Mat f;
  for (int i = 0; i < 3; ++i) ASSERT_EQ(s.read(f), FrameSource::Read::Frame);
  o.loop = false;
  FrameSource once(o);
  EXPECT_EQ(once.read(f), FrameSource::Read::Frame);
  EXPECT_EQ(once.read(f), FrameSource::Read::End);
  // A grey image stays grey (the tracker refuses it saying why).
  const std::string grey = d.path() + "/grey.png";
  ASSERT_TRUE(cv::imwrite(grey, cv::Mat(10, 10, CV_8UC1, cv::Scalar(7))));
  o.source = grey;
  FrameSource g(o);
  ASSERT_EQ(g.read(f), FrameSource::Read::Frame);
  EXPECT_EQ(f.channels(), 1);
}

TEST(FrameSource, AVideoFileToItsEndAndAgain) {
  TempDir d;
  const std::string file = d.path() + "/run.avi";
  {
    cv::VideoWriter w(file, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 5; ++i) w.write(frame(5 * i));
  }
  FrameSourceOptions o;
  o.source = file;
  o.loop = false;
  FrameSource s(o);
  EXPECT_EQ(s.kind(), SourceKind::VideoFile);
  cv::Mat f;
  int n = 0;
  while (s.read(f) == FrameSource::Read::Frame) {
    EXPECT_EQ(f.size(), cv::Size(64, 48));
    EXPECT_NEAR(f.at<cv::Vec3b>(24, 32)[0], 50 * n, 8) << n;  // JPEG: nearly the colour written
    ++n;
  }
  EXPECT_EQ(n, 5);
  o.loop = true;
  FrameSource again(o);
  for (int i = 0; i < 12; ++i) ASSERT_EQ(again.read(f), FrameSource::Read::Frame) << i;
  EXPECT_NEAR(f.at<cv::Vec3b>(24, 32)[0], 50 * (11 % 5), 8);
}

TEST(FrameSource, SourcesThatCannotBeOpenedSaySo) {
  TempDir d;
  FrameSourceOptions o;
  o.source = d.path() + "/nothing.avi";
  EXPECT_NE(errorOf(o).find("no such file or folder"), std::string::npos) << errorOf(o);
  o.source = d.path();
  EXPECT_NE(errorOf(o).find("holds no image file"), std::string::npos) << errorOf(o);
  o.source = d.path() + "/missing.png";
  EXPECT_NE(errorOf(o).find("no such image"), std::string::npos) << errorOf(o);
  std::ofstream(d.path() + "/junk.avi") << "not a video";
  o.source = d.path() + "/junk.avi";
  EXPECT_NE(errorOf(o).find("cannot open the video file"), std::string::npos) << errorOf(o);
  o.source = "/dev/video97";
  EXPECT_NE(errorOf(o).find("cannot open the video device '/dev/video97'"), std::string::npos) << errorOf(o);
  EXPECT_NE(errorOf(o).find("plugged in"), std::string::npos) << errorOf(o);
  o.source = "";
  EXPECT_FALSE(errorOf(o).empty());
}
