#pragma once
/**
 * @file synthetic_scene.h
 * @brief Synthetic camera images for the tracker's tests and benchmark, in the simulator's flat
 * colours: white wall above a horizon, grey floor below, the yellow target as the barrel-shaped
 * silhouette of an upright cylinder, an optional blue obstacle in front of it, optional coloured
 * distractors, Gaussian noise and a brightness factor. All sizes are normalised to the image size,
 * so one scene renders at any resolution. ROS-free.
 */
#include <opencv2/core.hpp>

#include <random>
#include <vector>

namespace yamabico_rl {
namespace vision {

/** @brief A filled rectangle of some colour (normalised coordinates). */
struct SyntheticPatch {
  cv::Rect2d rect;     //!< [-] x, width by image width; y, height by image height
  cv::Vec3b bgr;       //!< colour
  bool in_front = true; //!< drawn after the target (occludes it) or before (behind it)
};

struct SyntheticScene {
  cv::Vec3b wall{235, 235, 235};    //!< white walls (BGR)
  cv::Vec3b floor{90, 100, 110};    //!< grey floor
  cv::Vec3b target{0, 220, 240};    //!< yellow target
  cv::Vec3b obstacle{160, 70, 40};  //!< blue obstacle
  double horizon = 0.35;            //!< [-] row (by image height) where the wall meets the floor

  bool target_present = true;
  double target_cx = 0.5;      //!< [-] centre column of the cylinder (may lie outside [0, 1])
  double target_bottom = 0.7;  //!< [-] lowest row of its silhouette (may exceed 1: cut by the image edge)
  double target_height = 0.4;  //!< [-] silhouette height by image height
  double target_width = 0.3;   //!< [-] silhouette width by image width
  double target_curve = 0.08;  //!< [-] depth of the top and bottom arcs as a fraction of target_width * width

  std::vector<SyntheticPatch> patches;  //!< obstacles and distractors

  double brightness = 1.0;    //!< every colour is scaled by this (saturating)
  double noise_stddev = 0.0;  //!< [0..255] Gaussian noise per channel, from the rng given to render
};

/** @brief Yellow-ish and non-yellow colours used by the tests (BGR). */
namespace colours {
const cv::Vec3b kOrange{0, 128, 255};
const cv::Vec3b kGreen{40, 200, 40};
const cv::Vec3b kLime{0, 255, 170};       //!< yellow-green, hue 40 (80 deg)
const cv::Vec3b kWhite{250, 250, 250};
const cv::Vec3b kPaleYellow{200, 240, 245}; //!< low saturation yellow (cream)
const cv::Vec3b kBlue{160, 70, 40};
const cv::Vec3b kRed{30, 30, 220};
}  // namespace colours

/**
 * @brief Renders the scene into `image` (CV_8UC3, BGR, width x height).
 * @param noise_rng used when noise_stddev > 0 (may be null then)
 * @param target_mask when not null: CV_8U, 255 on the target's visible pixels (after occlusion),
 *        before brightness and noise
 */
void renderSyntheticScene(const SyntheticScene& scene, int width, int height, cv::Mat& image,
                          std::mt19937_64* noise_rng = nullptr, cv::Mat* target_mask = nullptr);

/**
 * @brief A random scene for benchmarks and agreement tests: a target present 90 % of the time at a
 * random position and distance (sometimes partly outside the image), an occluding obstacle half of
 * the time, a non-yellow distractor a quarter of the time; no noise.
 */
SyntheticScene randomSyntheticScene(std::mt19937_64& rng);

}  // namespace vision
}  // namespace yamabico_rl
