#pragma once
/**
 * @file camera_like_scene.h
 * @brief Camera-like images of the yellow target with exact ground truth, for measuring the tracker
 * on what a real camera delivers rather than on the simulator's flat renderings. ROS-free.
 *
 * A frame is a room corner (a shaded, tinted wall above the horizon, a textured floor below it) with
 * the target cylinder standing on the floor, lit from one side (Lambertian shading in linear light,
 * so its far side is darker) and seen through a camera model. Conditions, each drawn per frame:
 *  - target: position (sometimes cut by the image's left or right edge), distance (apparent height
 *    0.12 .. 1.1 of the image), the curvature of its rims, its paint;
 *  - a specular highlight: a bright, unsaturated vertical stripe where the surface normal halves the
 *    angle between light and camera, over the whole height or a part of it;
 *  - glare beside the target (a bright unsaturated patch touching its side);
 *  - occluders of other colours: a horizontal band across the target (a rail, a cable, a table edge),
 *    a thin pole in front of it, an obstacle hiding it from one side;
 *  - distractors: objects of non-target colours (orange, lime, cream, ...), a smaller yellow object
 *    elsewhere, a second, farther target;
 *  - the camera: exposure (gain, 0.6 .. 1.4), a colour cast (light colour and white balance as red
 *    and blue gains of 0.85 .. 1.2 and 0.75 .. 1.25, applied in linear light after the sensor clips),
 *    vignetting, lens or motion blur, sensor noise (sigma 1 .. 8), gamma 2.2, JPEG at quality 35 .. 95
 *    with 4:2:0 chroma subsampling.
 * Everything is drawn at twice the resolution and area-averaged to the output size (anti-aliased edges).
 *
 * Ground truth is the target's silhouette at the output resolution (a pixel belongs to it when at least
 * half of it is covered): the cylinder cut by the image border and by an obstacle hiding it from the
 * side, but not by the thin occluders in front of it (band, pole) nor by highlights (which are the
 * target's own surface). Its centre is the mean of the silhouette's pixel columns, its size the span
 * of its rows, as the tracker defines them; "visible" means the silhouette has any pixel.
 *
 * Two splits with disjoint seeds and disjoint materials (paints, wall, floor and distractor colours):
 * Tuning, to develop and tune the tracker on, and HeldOut, to report on and never tune on. Frame i of a
 * split and seed is the same image on every run and machine (std::mt19937_64, seeded per frame; only
 * OpenCV's resize, blur and JPEG codec are involved besides).
 */
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace yamabico_rl {
namespace vision {

/** @brief The two parts of the generator's frames. */
enum class CameraSplit { Tuning, HeldOut };
/** @brief "tuning" or "held-out". */
const char* splitName(CameraSplit split);
/** @brief "tuning" / "held-out" (also "heldout"); anything else throws std::invalid_argument. */
CameraSplit parseSplit(const std::string& name);

/** @brief Conditions of a frame, as bit indices (CameraLikeFrame::conditions has bit 1 << index). */
enum CameraCondition : int {
  kCondNoTarget = 0,         //!< no target in the picture
  kCondEdge,                 //!< the target is cut by the image's left or right edge
  kCondHighlight,            //!< specular stripe on the target
  kCondGlare,                //!< bright unsaturated patch beside the target
  kCondBand,                 //!< horizontal occluder across the target
  kCondPole,                 //!< thin vertical occluder in front of the target
  kCondSideOccluder,         //!< obstacle hiding the target from one side
  kCondColourDistractor,     //!< objects of other colours (orange, lime, cream, ...)
  kCondYellowDistractor,     //!< a smaller yellow object elsewhere
  kCondSecondTarget,         //!< a second, farther target elsewhere
  kCondColourCast,           //!< channel gains more than 5 % apart
  kCondGain,                 //!< exposure more than 15 % off
  kCondVignette,             //!< darker corners
  kCondBlur,                 //!< Gaussian (lens) blur
  kCondMotionBlur,           //!< horizontal motion blur
  kCondNoise,                //!< sensor noise sigma >= 3 (0..255)
  kCondJpeg,                 //!< JPEG compressed
  kNumCameraConditions
};
/** @brief "no_target", "edge", "highlight", ... (the JSON keys of the benchmark). */
const char* conditionName(int condition);

/** @brief The target as it really is in a frame. */
struct CameraLikeTruth {
  bool visible = false;       //!< the silhouette has at least one pixel
  double cx = 0.0, cy = 0.0;  //!< [px] mean column and row of the silhouette's pixels
  cv::Rect bbox;              //!< [px] its bounding box
  int area = 0;               //!< [px] its pixels
  int size_height = 0;        //!< [px] rows it spans (bbox.height)
  double cx_norm = 0.0;       //!< [-] (cx + 0.5) / width
  double size_measure = 0.0;  //!< [-] size_height / height
};

/** @brief One generated image, its truth and its conditions. */
struct CameraLikeFrame {
  cv::Mat image;           //!< CV_8UC3, BGR
  cv::Mat truth_mask;      //!< CV_8U, 255 on the silhouette
  CameraLikeTruth truth;
  uint32_t conditions = 0; //!< bit (1 << CameraCondition) per condition present
  // Some of the drawn values, for listing a frame.
  double exposure = 1.0, gain_r = 1.0, gain_b = 1.0, blur_sigma = 0.0, noise_sigma = 0.0;
  int jpeg_quality = 0;    //!< 0: not compressed
  cv::Vec3b paint;         //!< the target's paint (BGR, under white light, before shading)

  bool has(int condition) const { return (conditions >> condition) & 1u; }
};

/** @brief How a tracker's answer for a frame compares with the truth. */
enum class Verdict { Right, Missed, FalseDetection, CentreOff, SizeOff, CentreAndSizeOff };
/** @brief "right", "missed", "false detection", "centre", "size", "centre and size". */
const char* verdictName(Verdict v);

/**
 * @brief Right when visibility agrees with the truth and, if the target is seen, the centre lies within
 * tol_x [-] (of the width) and the size measure within tol_size [-] (of the height) of the truth.
 * @param cx_norm, size_measure the tracker's Detection::cx_norm and size_measure
 */
Verdict judge(const CameraLikeTruth& truth, bool visible, double cx_norm, double size_measure, double tol_x,
              double tol_size);

/** @brief The generator: frame(i) of a split, a seed and an image size. */
class CameraLikeScenes {
 public:
  /** @throws std::invalid_argument for a size outside 32 .. 2048 px. */
  CameraLikeScenes(CameraSplit split, uint64_t seed, int width, int height);

  /** @brief Paints every target (and the yellow distractors) this colour instead of the split's paints. */
  void setPaint(const cv::Vec3b& bgr) {
    paint_override_ = true;
    paint_ = bgr;
  }

  /** @brief Frame `index`, the same for the same split, seed, size and paint. */
  CameraLikeFrame frame(uint64_t index) const;

  CameraSplit split() const { return split_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  CameraSplit split_;
  uint64_t seed_;
  int width_, height_;
  bool paint_override_ = false;
  cv::Vec3b paint_;
};

}  // namespace vision
}  // namespace yamabico_rl
