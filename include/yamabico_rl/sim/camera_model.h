#pragma once
/**
 * @file camera_model.h
 * @brief Pinhole camera on the robot and a fast renderer of the field as it sees it.
 *
 * The camera sits mount_x ahead of the robot centre at mount_height, looks along the robot's
 * heading, tilted tilt_deg down (no roll), with a horizontal field of view hfov_deg, square pixels
 * and the principal point at the image centre. The renderer draws floor, walls, the yellow target
 * cylinder and the (non-yellow) obstacle with correct occlusion (painter's algorithm over convex
 * solids):
 *  - the background is sky above the horizon and floor below it (the camera has no roll, so the
 *    horizon is an image row);
 *  - the four inner wall faces (and the wall tops when the camera is above them) are drawn next; seen
 *    from inside the convex field they never overlap each other nor hide anything inside the field;
 *  - target and obstacle are vertical prisms (a cylinder is a kCylinderSides-gon of the same area, a
 *    box has 4 sides). Each is clipped against the near plane, projected, and its convex hull filled;
 *    the farther one is drawn first. The order comes from a separating line of the two footprints:
 *    the solid on the camera's side of it is the nearer for every ray that meets both, which is exact
 *    for disjoint convex footprints. The top face is shaded when the camera is above it.
 * Pixels are sampled at their centres (a pixel is covered when its centre is inside a polygon).
 * The robot's own body is not drawn. ROS-free: OpenCV core only. render() is const and may be called
 * from several threads at once (its scratch buffers are thread-local).
 */
#include <opencv2/core.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "yamabico_rl/sim/sim_config.h"
#include "yamabico_rl/sim/types.h"

namespace yamabico_rl {
namespace sim {

/** @brief Colours of the rendered world (BGR, 0..255). */
struct SceneColors {
  cv::Vec3b sky{200, 200, 200};        //!< above the walls
  cv::Vec3b floor{90, 100, 110};       //!< grey-brown floor
  cv::Vec3b wall{235, 235, 235};       //!< white walls facing +-y (the walls along x)
  cv::Vec3b wall_side{215, 215, 215};  //!< walls facing +-x, a little darker so the corners show
  cv::Vec3b wall_top{150, 150, 150};   //!< top face of the walls
  cv::Vec3b target{0, 220, 240};       //!< yellow target (BGR)
  cv::Vec3b target_top{0, 180, 200};   //!< its top face, darker
  cv::Vec3b obstacle{160, 70, 40};     //!< blue obstacle (BGR)
  cv::Vec3b obstacle_top{120, 50, 30};
};

/** @brief Intrinsics of the camera (for sensor_msgs/CameraInfo), [px]. */
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

/** @brief A point of the world projected into the image. */
struct Projection {
  bool in_front = false;  //!< the point is in front of the camera (positive depth)
  double u = 0, v = 0;    //!< [px] image coordinates, u right, v down, (0,0) the top-left pixel's corner
  double depth = 0;       //!< [m] along the optical axis
};

class CameraModel {
 public:
  /** @brief Sides of the prism that stands for a cylinder. */
  static constexpr int kCylinderSides = 40;
  /** @brief [m] near clipping distance along the optical axis. */
  static constexpr double kNearClip = 1e-3;

  /**
   * @brief Precomputes intrinsics, colour rows and (when camera.noise_stddev > 0) the noise table.
   * Throws std::invalid_argument when the image size is outside 1..4096, hfov_deg outside (0, 180),
   * tilt_deg outside (-90, 90) or a field size is not positive and finite.
   */
  CameraModel(const CameraConfig& camera, const FieldConfig& field, SceneColors colors = SceneColors());

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraConfig& config() const { return camera_; }
  const SceneColors& colors() const { return colors_; }

  /** @brief Camera pose in the map frame for a robot pose: x, y [m] and yaw [rad]; height is mount_height. */
  Pose2D cameraPose(const Pose2D& robot) const;

  /**
   * @brief Projects a map-frame point (x, y, z) [m] seen from a robot pose. u, v are filled only
   * when the point is in front (depth > 0).
   */
  Projection project(const Pose2D& robot, double x, double y, double z) const;

  /**
   * @brief Renders the view from the robot pose into `image` (CV_8UC3, BGR, width x height; it is
   * (re)allocated when its size or type differs, otherwise written in place without allocation).
   * `noise`, when given and noise_stddev > 0, adds Gaussian pixel noise (per channel, rounded,
   * clamped to 0..255): the rows of a fixed table of N(0, noise_stddev) samples are read at
   * offsets drawn from `noise`, so a seeded generator gives a reproducible image.
   * Throws std::invalid_argument when the pose or the scene holds a non-finite number. An obstacle
   * with Shape::None or a non-positive size is not drawn. Any finite pose renders without error,
   * even outside the field or inside an object (the view is then simply not physical).
   */
  void render(const Scenario& scene, const Pose2D& robot, cv::Mat& image, std::mt19937_64* noise = nullptr) const;

 private:
  struct Frame;  // camera position and axes for one robot pose (defined in the source)

  enum ColorIndex { kSky, kFloor, kWall, kWallSide, kWallTop, kTarget, kTargetTop, kObstacle, kObstacleTop, kColorCount };

  Frame frameFor(const Pose2D& robot) const;
  void addNoise(cv::Mat& image, std::mt19937_64& rng) const;

  CameraConfig camera_;
  FieldConfig field_;
  SceneColors colors_;
  CameraIntrinsics intrinsics_;
  double sin_tilt_ = 0, cos_tilt_ = 1;
  double cyl_cos_[kCylinderSides], cyl_sin_[kCylinderSides];  // unit directions of the prism's corners
  double cyl_scale_ = 1;                                      // corner radius / cylinder radius (same area)
  std::vector<uint8_t> color_rows_;                           // kColorCount rows of width pixels each
  std::vector<uint8_t> noise_pos_, noise_neg_;                // N(0, noise_stddev) samples, rounded: +/- parts
};

}  // namespace sim
}  // namespace yamabico_rl
