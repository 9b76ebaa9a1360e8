#pragma once
/**
 * @file image_input.h
 * @brief A camera image, as a driver delivers it (sensor_msgs/Image's data, size, step and encoding),
 * made ready for the tracker: bgr8 and rgb8 as they are, the common other colour encodings converted,
 * the rest refused with a message that says why and what to do. ROS-free (OpenCV only).
 *
 * | encoding | what happens |
 * | --- | --- |
 * | bgr8, rgb8 | used in place (no copy) |
 * | yuv422 (UYVY, the ROS name), uyvy, yuv422_yuy2, yuyv (YUYV) | converted to bgr8 (BT.601, as V4L cameras deliver) |
 * | bgra8, rgba8 | converted (alpha dropped) |
 * | mono8, mono16 | refused: no colour, and the target is found by its colour |
 * | bayer_* | refused: not debayered (image_proc's debayer, or the driver's colour mode) |
 * | anything else (16-bit, float, ...) | refused, naming the encodings that are taken |
 */
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

#include "yamabico_rl/vision/colour_threshold.h"

namespace yamabico_rl {
namespace vision {

/** @brief An image the tracker takes: CV_8UC3 in `encoding` (bgr8 or rgb8). */
struct TrackerImage {
  cv::Mat image;       //!< a view of the caller's data or of the scratch buffer
  Encoding encoding = Encoding::Bgr8;
  bool converted = false;  //!< the data was converted into the scratch buffer
};

/**
 * @brief The tracker's view of a camera image.
 * @param data, size the image bytes (step * height of them at least)
 * @param step [bytes] per row
 * @param scratch holds the converted image when a conversion is needed (reused between calls)
 * @throws std::invalid_argument for a refused encoding (see the table) or a malformed image (zero
 *         size, step shorter than a row, data shorter than step * height, odd width for YUV 4:2:2);
 *         the message names the encoding and says what to do
 */
TrackerImage toTrackerImage(const uint8_t* data, size_t size, int width, int height, size_t step,
                            const std::string& encoding, cv::Mat& scratch);

/** @brief Whether the encoding is converted (not bgr8/rgb8) or taken as it is; false when refused. */
bool isConvertedEncoding(const std::string& encoding);

}  // namespace vision
}  // namespace yamabico_rl
