#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <random>
#include <stdexcept>

#include "yamabico_rl/sim/camera_model.h"

using namespace yamabico_rl::sim;

namespace {

// Saves a render for a human to look at when YAMABICO_TEST_IMAGE_DIR is set.
void save(const std::string& name, const cv::Mat& img) {
  if (const char* dir = std::getenv("YAMABICO_TEST_IMAGE_DIR")) cv::imwrite(std::string(dir) + "/" + name, img);
}

struct Blob {
  int count = 0;
  double u = 0, v = 0;  // centroid of the pixel centres [px]
};

/** First and last row of column `col` painted `color`; first is -1 when none is. */
std::pair<int, int> rowSpan(const cv::Mat& img, int col, const cv::Vec3b& color) {
  int first = -1, last = -1;
  for (int row = 0; row < img.rows; ++row) {
    if (img.at<cv::Vec3b>(row, col) == color) {
      if (first < 0) first = row;
      last = row;
    }
  }
  return {first, last};
}

// Pixels of exactly one of the given colours (noise-free renders only).
Blob blobOf(const cv::Mat& img, const cv::Vec3b& a, const cv::Vec3b& b) {
  Blob out;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b& p = img.at<cv::Vec3b>(r, c);
      if (p == a || p == b) {
        ++out.count;
        out.u += c + 0.5;
        out.v += r + 0.5;
      }
    }
  }
  if (out.count > 0) {
    out.u /= out.count;
    out.v /= out.count;
  }
  return out;
}

class CameraModelTest : public ::testing::Test {
 protected:
  CameraConfig camera;
  FieldConfig field;
  SceneColors colors;

  Blob yellow(const cv::Mat& img) const { return blobOf(img, colors.target, colors.target_top); }
  Blob blue(const cv::Mat& img) const { return blobOf(img, colors.obstacle, colors.obstacle_top); }

  // A scenario with the target at (tx, ty) and no obstacle.
  static Scenario scene(double tx, double ty) {
    Scenario s;
    s.target_x = tx;
    s.target_y = ty;
    return s;
  }
  static Obstacle cylinder(double x, double y, double d) {
    Obstacle o;
    o.shape = Obstacle::Shape::Cylinder;
    o.x = x;
    o.y = y;
    o.width = o.height = d;
    return o;
  }
  static Obstacle box(double x, double y, double w, double h, double theta) {
    Obstacle o;
    o.shape = Obstacle::Shape::Box;
    o.x = x;
    o.y = y;
    o.width = w;
    o.height = h;
    o.theta = theta;
    return o;
  }
};

TEST_F(CameraModelTest, IntrinsicsFollowTheConfig) {
  CameraModel cam(camera, field);
  const CameraIntrinsics& k = cam.intrinsics();
  EXPECT_EQ(k.width, 160);
  EXPECT_EQ(k.height, 120);
  EXPECT_NEAR(k.fx, 80.0 / std::tan(M_PI / 6), 1e-9);
  EXPECT_DOUBLE_EQ(k.fy, k.fx);
  EXPECT_DOUBLE_EQ(k.cx, 80.0);
  EXPECT_DOUBLE_EQ(k.cy, 60.0);
}

TEST_F(CameraModelTest, CameraPoseIsAheadOfTheRobot) {
  CameraModel cam(camera, field);
  const Pose2D p = cam.cameraPose({1.0, 2.0, M_PI / 2});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0 + camera.mount_x, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
}

TEST_F(CameraModelTest, ProjectOpticalAxisAndBehind) {
  CameraModel cam(camera, field);
  const Pose2D robot{1.0, 1.0, 0.3};
  const Pose2D eye = cam.cameraPose(robot);
  const double t = deg2rad(camera.tilt_deg);
  const double d = 1.7;
  const double ax = std::cos(robot.theta) * std::cos(t), ay = std::sin(robot.theta) * std::cos(t), az = -std::sin(t);
  Projection p = cam.project(robot, eye.x + d * ax, eye.y + d * ay, camera.mount_height + d * az);
  ASSERT_TRUE(p.in_front);
  EXPECT_NEAR(p.u, cam.intrinsics().cx, 1e-9);
  EXPECT_NEAR(p.v, cam.intrinsics().cy, 1e-9);
  EXPECT_NEAR(p.depth, d, 1e-9);

  p = cam.project(robot, eye.x - d * ax, eye.y - d * ay, camera.mount_height - d * az);
  EXPECT_FALSE(p.in_front);
  EXPECT_LT(p.depth, 0);

  // Left of the heading is left in the image; up is up.
  const double lx = -std::sin(robot.theta), ly = std::cos(robot.theta);
  p = cam.project(robot, eye.x + d * ax + 0.2 * lx, eye.y + d * ay + 0.2 * ly, camera.mount_height + d * az);
  EXPECT_LT(p.u, cam.intrinsics().cx - 5);
  p = cam.project(robot, eye.x + d * ax, eye.y + d * ay, camera.mount_height + d * az + 0.2);
  EXPECT_LT(p.v, cam.intrinsics().cy - 5);
}

TEST_F(CameraModelTest, TargetStraightAheadIsCentred) {
  CameraModel cam(camera, field);
  cv::Mat img;
  const Pose2D robot{0.5, 1.5, 0.0};
  const double tx = 2.0, r = 0.5 * field.target_diameter;
  cam.render(scene(tx, 1.5), robot, img);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 120);
  save("camera_ahead.png", img);
  const Blob b = yellow(img);
  ASSERT_GT(b.count, 100);
  EXPECT_NEAR(b.u, 80.0, 0.5);

  // At the centre column the target spans from its front top point to its front bottom point.
  const Projection top = cam.project(robot, tx - r, 1.5, field.target_height);
  const Projection bottom = cam.project(robot, tx - r, 1.5, 0.0);
  const auto [first, last] = rowSpan(img, 80, colors.target);
  ASSERT_GE(first, 0);
  EXPECT_NEAR(first + 0.5, top.v, 1.0);
  EXPECT_NEAR(last + 0.5, bottom.v, 1.0);
}

TEST_F(CameraModelTest, TargetLeftRendersLeftAndRightRendersRight) {
  CameraModel cam(camera, field);
  cv::Mat img;
  cam.render(scene(2.0, 2.1), {0.5, 1.5, 0.0}, img);
  save("camera_left.png", img);
  const Blob left = yellow(img);
  ASSERT_GT(left.count, 50);
  EXPECT_LT(left.u, 60.0);
  cam.render(scene(2.0, 0.9), {0.5, 1.5, 0.0}, img);
  const Blob right = yellow(img);
  ASSERT_GT(right.count, 50);
  EXPECT_GT(right.u, 100.0);
  // Mirror images of each other.
  EXPECT_NEAR(left.u + right.u, 160.0, 0.5);
  EXPECT_EQ(left.count, right.count);
}

TEST_F(CameraModelTest, FartherTargetIsSmaller) {
  CameraModel cam(camera, field);
  cv::Mat img;
  cam.render(scene(1.2, 1.5), {0.3, 1.5, 0.0}, img);
  const int near = yellow(img).count;
  cam.render(scene(2.6, 1.5), {0.3, 1.5, 0.0}, img);
  const int far = yellow(img).count;
  EXPECT_GT(near, 3 * far);
  EXPECT_GT(far, 0);
}

TEST_F(CameraModelTest, TargetBehindTheCameraIsNotDrawn) {
  CameraModel cam(camera, field);
  cv::Mat img;
  cam.render(scene(0.5, 1.5), {2.0, 1.5, 0.0}, img);
  EXPECT_EQ(yellow(img).count, 0);
}

// Renders the scene with and without the obstacle and with the target moved away (obstacle alone).
struct OcclusionImages {
  cv::Mat both, target_only, obstacle_only;
};
/** Pixels of the target alone that the obstacle alone also paints, and those the scene does not show yellow. */
struct BehindCounts {
  int covered = 0, blue_over_target = 0;
};
BehindCounts countBehind(const OcclusionImages& im, const cv::Vec3b& target, const cv::Vec3b& obstacle) {
  BehindCounts n;
  for (int r = 0; r < im.both.rows; ++r) {
    for (int c = 0; c < im.both.cols; ++c) {
      if (im.target_only.at<cv::Vec3b>(r, c) != target) continue;
      if (im.obstacle_only.at<cv::Vec3b>(r, c) == obstacle) ++n.covered;
      if (im.both.at<cv::Vec3b>(r, c) != target) ++n.blue_over_target;
    }
  }
  return n;
}
OcclusionImages renderOcclusion(const CameraModel& cam, Scenario s, const Pose2D& robot) {
  OcclusionImages out;
  cam.render(s, robot, out.both);
  Scenario t = s;
  t.obstacle.shape = Obstacle::Shape::None;
  cam.render(t, robot, out.target_only);
  Scenario o = s;
  // Behind the camera (the robot looks along +x in these tests).
  o.target_x = robot.x - 0.6;
  cam.render(o, robot, out.obstacle_only);
  return out;
}

TEST_F(CameraModelTest, ObstacleInFrontHidesTheTarget) {
  CameraModel cam(camera, field);
  const Pose2D robot{0.7, 1.5, 0.0};
  for (const Obstacle& ob : {cylinder(1.5, 1.55, 0.3), box(1.5, 1.6, 0.3, 0.2, 0.4)}) {
    Scenario s = scene(2.4, 1.5);
    s.obstacle = ob;
    const OcclusionImages im = renderOcclusion(cam, s, robot);
    save(ob.shape == Obstacle::Shape::Box ? "camera_occl_box.png" : "camera_occl_cyl.png", im.both);
    const int alone = yellow(im.target_only).count;
    const int hidden = yellow(im.both).count;
    EXPECT_GT(alone, 0);
    EXPECT_LT(hidden, alone);
    int was_yellow_now_blue = 0, target_over_obstacle = 0, obstacle_pixels = 0;
    for (int r = 0; r < im.both.rows; ++r) {
      for (int c = 0; c < im.both.cols; ++c) {
        const cv::Vec3b& p = im.both.at<cv::Vec3b>(r, c);
        const bool blue_alone = im.obstacle_only.at<cv::Vec3b>(r, c) == colors.obstacle;
        if (im.target_only.at<cv::Vec3b>(r, c) == colors.target && p == colors.obstacle) ++was_yellow_now_blue;
        if (blue_alone) {
          ++obstacle_pixels;
          if (p != colors.obstacle) ++target_over_obstacle;
        }
      }
    }
    EXPECT_GT(was_yellow_now_blue, 50);
    EXPECT_GT(obstacle_pixels, 0);
    EXPECT_EQ(target_over_obstacle, 0);
  }
}

TEST_F(CameraModelTest, ObstacleBehindTheTargetNeverPaintsOverIt) {
  CameraModel cam(camera, field);
  const Pose2D robot{0.4, 1.5, 0.0};
  Scenario s = scene(1.4, 1.5);
  s.obstacle = box(2.3, 1.85, 0.5, 0.5, 0.3);
  const OcclusionImages im = renderOcclusion(cam, s, robot);
  const auto [covered, blue_over_target] = countBehind(im, colors.target, colors.obstacle);
  EXPECT_GT(covered, 50);  // the two silhouettes overlap, so the order matters
  EXPECT_EQ(blue_over_target, 0);
  EXPECT_GT(blue(im.both).count, 0);
}

// A long thin plate whose nearest point is nearer to the camera than the target's, while it stands
// behind the target along every ray that meets both: ordering by nearest distance would be wrong.
TEST_F(CameraModelTest, OrderComesFromASeparatingLineNotFromDistance) {
  CameraModel cam(camera, field);
  const Pose2D robot{0.3, 1.0, 0.0};
  const Pose2D eye = cam.cameraPose(robot);
  const double ax = 2.3, ay = 0.95, bx = 0.55, by = 1.45;  // plate end points
  Scenario s = scene(1.2, 1.0);
  s.obstacle = box(0.5 * (ax + bx), 0.5 * (ay + by), std::hypot(bx - ax, by - ay), 0.04, std::atan2(by - ay, bx - ax));
  const double plate_near = std::hypot(bx - eye.x, by - eye.y) - 0.02;
  const double target_near = std::hypot(s.target_x - eye.x, s.target_y - eye.y) - 0.5 * field.target_diameter;
  ASSERT_LT(plate_near, target_near);  // the premise of the test

  const OcclusionImages im = renderOcclusion(cam, s, robot);
  save("camera_plate.png", im.both);
  const auto [covered, blue_over_target] = countBehind(im, colors.target, colors.obstacle);
  EXPECT_GT(covered, 50);
  EXPECT_EQ(blue_over_target, 0);
}

TEST_F(CameraModelTest, FloorBelowWallsBelowSky) {
  CameraModel cam(camera, field);
  cv::Mat img;
  // Facing the x = size wall from the middle; the target is behind.
  cam.render(scene(0.5, 1.5), {1.5, 1.5, 0.0}, img);
  save("camera_wall.png", img);
  for (int c = 0; c < img.cols; ++c) {
    ASSERT_EQ(img.at<cv::Vec3b>(img.rows - 1, c), colors.floor) << "column " << c;
    ASSERT_EQ(img.at<cv::Vec3b>(0, c), colors.sky) << "column " << c;
  }
  // The wall's bottom edge is where the floor point at the wall projects.
  const Projection foot = cam.project({1.5, 1.5, 0.0}, field.size, 1.5, 0.0);
  const Projection head = cam.project({1.5, 1.5, 0.0}, field.size, 1.5, field.wall_height);
  const auto [first, last] = rowSpan(img, 80, colors.wall_side);
  ASSERT_GE(first, 0);
  EXPECT_NEAR(first + 0.5, head.v, 1.0);
  EXPECT_NEAR(last + 0.5, foot.v, 1.0);
  // More than a third of the image is floor, all of it below the wall.
  int floor_pixels = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      if (img.at<cv::Vec3b>(r, c) == colors.floor) {
        ++floor_pixels;
        ASSERT_GT(r, last);
      }
    }
  }
  EXPECT_GT(floor_pixels, img.rows * img.cols / 3);
}

TEST_F(CameraModelTest, FarCornerSeparatesTheTwoWalls) {
  CameraModel cam(camera, field);
  cv::Mat img;
  const Pose2D robot{0.8, 0.8, M_PI / 4};
  cam.render(scene(0.3, 0.3), robot, img);
  save("camera_corner.png", img);
  const Projection corner = cam.project(robot, field.size, field.size, 0.5 * field.wall_height);
  ASSERT_TRUE(corner.in_front);
  EXPECT_NEAR(corner.u, 80.0, 1e-6);
  const int row = static_cast<int>(corner.v);
  EXPECT_EQ(img.at<cv::Vec3b>(row, 70), colors.wall);       // the y = size wall, on the left
  EXPECT_EQ(img.at<cv::Vec3b>(row, 90), colors.wall_side);  // the x = size wall, on the right
}

TEST_F(CameraModelTest, TouchingTheTargetStillShowsYellow) {
  CameraModel cam(camera, field);
  cv::Mat img;
  // Robot front face (length 0.40) touches the target surface; the camera is 0.05 m from it.
  const double r = 0.5 * field.target_diameter;
  cam.render(scene(1.0 + 0.2 + r, 1.5), {1.0, 1.5, 0.0}, img);
  save("camera_touch.png", img);
  EXPECT_GT(yellow(img).count, img.rows * img.cols / 2);
  EXPECT_NEAR(yellow(img).u, 80.0, 1.0);
  // Camera on and inside the target surface: no crash, still yellow.
  for (double gap : {0.0, -0.01, -0.1, -r}) {
    ASSERT_NO_THROW(cam.render(scene(1.0 + camera.mount_x + r + gap, 1.5), {1.0, 1.5, 0.0}, img));
    EXPECT_GT(yellow(img).count, 0) << "gap " << gap;
  }
}

TEST_F(CameraModelTest, TopFaceIsShadedWhenTheCameraIsAbove) {
  camera.mount_height = 1.2;
  camera.tilt_deg = 30;
  CameraModel cam(camera, field);
  cv::Mat img;
  Scenario s = scene(1.8, 1.5);
  s.obstacle = box(1.8, 2.3, 0.4, 0.3, 0.5);
  cam.render(s, {0.6, 1.7, 0.0}, img);
  save("camera_top.png", img);
  EXPECT_GT(blobOf(img, colors.target_top, colors.target_top).count, 20);
  EXPECT_GT(blobOf(img, colors.obstacle_top, colors.obstacle_top).count, 20);
  EXPECT_GT(blobOf(img, colors.target, colors.target).count, 20);
  EXPECT_GT(blobOf(img, colors.wall_top, colors.wall_top).count, 0);
}

TEST_F(CameraModelTest, ImageIsReusedWithoutReallocation) {
  CameraModel cam(camera, field);
  cv::Mat img;
  cam.render(scene(2.0, 1.5), {0.5, 1.5, 0.0}, img);
  const uchar* data = img.data;
  cam.render(scene(2.0, 1.0), {0.6, 1.4, 0.2}, img);
  EXPECT_EQ(img.data, data);
  cv::Mat wrong(10, 10, CV_8UC1);
  cam.render(scene(2.0, 1.5), {0.5, 1.5, 0.0}, wrong);
  EXPECT_EQ(wrong.type(), CV_8UC3);
  EXPECT_EQ(wrong.cols, 160);
}

TEST_F(CameraModelTest, NoiseIsSeededAndBounded) {
  camera.noise_stddev = 6.0;
  CameraModel noisy(camera, field);
  camera.noise_stddev = 0.0;
  CameraModel clean(camera, field);
  const Scenario s = scene(2.0, 1.5);
  const Pose2D robot{0.5, 1.5, 0.0};
  cv::Mat ref, a, b, c, none;
  clean.render(s, robot, ref);
  noisy.render(s, robot, none);  // no generator: no noise
  EXPECT_EQ(cv::norm(ref, none, cv::NORM_INF), 0.0);
  std::mt19937_64 g1(7), g2(7), g3(8);
  noisy.render(s, robot, a, &g1);
  noisy.render(s, robot, b, &g2);
  noisy.render(s, robot, c, &g3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  // The mean absolute deviation of a Gaussian is 0.8 sigma (a little less here where clamped).
  const double mad = cv::norm(a, ref, cv::NORM_L1) / (a.total() * a.channels());
  EXPECT_NEAR(mad, 0.8 * 6.0, 0.6);
  // Consecutive frames from one generator differ.
  noisy.render(s, robot, b, &g1);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0.0);
}

TEST_F(CameraModelTest, BadInputIsRefused) {
  CameraModel cam(camera, field);
  cv::Mat img;
  EXPECT_THROW(cam.render(scene(2, 1.5), {NAN, 1.5, 0.0}, img), std::invalid_argument);
  EXPECT_THROW(cam.render(scene(2, 1.5), {0.5, 1.5, INFINITY}, img), std::invalid_argument);
  EXPECT_THROW(cam.render(scene(NAN, 1.5), {0.5, 1.5, 0.0}, img), std::invalid_argument);
  CameraConfig bad = camera;
  bad.width = 0;
  EXPECT_THROW(CameraModel(bad, field), std::invalid_argument);
  bad = camera;
  bad.hfov_deg = 180;
  EXPECT_THROW(CameraModel(bad, field), std::invalid_argument);
  bad = camera;
  bad.tilt_deg = 90;
  EXPECT_THROW(CameraModel(bad, field), std::invalid_argument);
  FieldConfig bad_field = field;
  bad_field.target_diameter = 0;
  EXPECT_THROW(CameraModel(camera, bad_field), std::invalid_argument);
  // Degenerate obstacles are simply not drawn.
  Scenario s = scene(2, 1.5);
  s.obstacle = box(1.2, 1.5, 0.0, 0.3, 0.0);
  ASSERT_NO_THROW(cam.render(s, {0.5, 1.5, 0.0}, img));
  EXPECT_EQ(blue(img).count, 0);
}

TEST_F(CameraModelTest, RandomSweepNeverFails) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> in_field(0.0, field.size), angle(-M_PI, M_PI), size(0.05, 0.6);
  std::uniform_int_distribution<int> shape(0, 2);
  camera.noise_stddev = 3.0;
  CameraModel small(camera, field);
  CameraConfig big_cfg = camera;
  big_cfg.width = 640;
  big_cfg.height = 480;
  big_cfg.tilt_deg = -20;
  CameraModel big(big_cfg, field);
  cv::Mat img;
  int with_yellow = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    Scenario s = scene(in_field(rng), in_field(rng));
    s.obstacle.shape = static_cast<Obstacle::Shape>(shape(rng));
    s.obstacle.x = in_field(rng);
    s.obstacle.y = in_field(rng);
    s.obstacle.theta = angle(rng);
    s.obstacle.width = size(rng);
    s.obstacle.height = s.obstacle.shape == Obstacle::Shape::Cylinder ? s.obstacle.width : size(rng);
    Pose2D robot{in_field(rng), in_field(rng), angle(rng)};
    if (i % 10 == 0) robot = {static_cast<double>(i % 4 < 2 ? 0 : 3), static_cast<double>(i % 3), angle(rng)};
    if (i % 17 == 0) {  // the camera exactly at a corner of the target's prism
      const Pose2D eye = small.cameraPose(robot);
      s.target_x = eye.x - 0.5 * field.target_diameter;
      s.target_y = eye.y;
    }
    const CameraModel& cam = i % 8 == 0 ? big : small;
    ASSERT_NO_THROW(cam.render(s, robot, img, i % 2 ? &rng : nullptr)) << "iteration " << i;
    ASSERT_EQ(img.cols, cam.intrinsics().width);
    ASSERT_EQ(img.rows, cam.intrinsics().height);
    if (i % 2 == 0 && &cam == &small && yellow(img).count > 0) ++with_yellow;
  }
  EXPECT_GT(with_yellow, n / 20);  // the sweep does look at the target now and then
}

}  // namespace
