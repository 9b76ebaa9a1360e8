#pragma once
/**
 * @file debug_draw.h
 * @brief The tracker's debug image: the camera image with the blob's pixels tinted, its box, its
 * centroid, the position thresholds and the vision state written on it (with the number of pieces
 * when the target was found in several). ROS-free (OpenCV only).
 */
#include <opencv2/core.hpp>

#include "yamabico_rl/vision/blob_tracker.h"

namespace yamabico_rl {
namespace vision {

/**
 * @brief Draws the debug image.
 * @param image the camera image (CV_8UC3 in `encoding`)
 * @param out BGR8 image of the same size (reallocated as needed)
 * @param state the vision state (0..10) to write in the corner
 */
void drawDebugImage(const cv::Mat& image, Encoding encoding, const Detection& detection, int state,
                    const BlobTracker& tracker, cv::Mat& out);

}  // namespace vision
}  // namespace yamabico_rl
