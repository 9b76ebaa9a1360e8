#pragma once
/**
 * @file blob_tracker.h
 * @brief Finds the yellow target in a camera image: colour threshold, connected components, the
 * pieces that make up one target taken together, the largest such target above a minimum area.
 * ROS-free (OpenCV only).
 *
 * One target from its pieces (merge_gap > 0, the default): on a camera's images the target's colour
 * often comes in several connected pieces: a glossy highlight (bright, unsaturated) splits it into a
 * left and a right piece, an occluder of another colour across it into a top and a bottom piece, JPEG
 * blocks at the image edge chip bits off. Every piece of at least min_area is found; two pieces (or
 * groups of them) are one target when they lie side by side, sharing at least merge_overlap of the
 * taller one's rows, or one above the other, sharing that much of the wider one's columns, with a gap
 * of at most merge_gap of their joint height between them. The target is the group with the most
 * pixels. Its centre is the centroid of its silhouette with every row filled from its leftmost to its
 * rightmost pixel (so a highlight stripe or a thin pole inside it does not pull the centre aside);
 * area, box and size are those of its pixels. A single blob with one run of the colour per row (the
 * simulator's target unless the obstacle stands in front of its middle) gives exactly the plain
 * pipeline's numbers. With merging on, two camera effects are taken into account besides: a highlight
 * stripe between the target's colour and the image border is carried into its rows (highlight_edge.h),
 * and the size's top and bottom rows are those where the luma steps, not where JPEG's half-resolution
 * colour fades out (luma_edge.h); neither changes anything on flat renderings. See docs/TRACKER.md.
 *
 * Two implementations with the same output:
 *  - BlobTracker, the fast one used by the node and the trainer. The colour test is an exact
 *    equivalent of the HSV box computed from B, G, R (no colour conversion; runs of one colour, as
 *    in flat-shaded renderings, are tested once). At full resolution (k = 1, the automatic choice up
 *    to 319 px wide) it labels 8-connected runs of pixels, which gives exactly the result of the
 *    plain pipeline. Above that it scans only one row in k (k = subsample) at full horizontal
 *    resolution, labels the runs on those rows on a grid of k x k blocks, and refines the chosen blob
 *    block by block from there: a block between two fully-inside row segments is counted whole, any
 *    other block next to the blob is tested pixel by pixel, and the growth continues into a
 *    neighbouring block wherever a pixel of the colour lies on the border (or corner) facing it,
 *    which is what 8-connectivity needs. See docs/TRACKER.md for when this equals the
 *    full-resolution result (in short: always on flat-coloured scenes, unless another blob of the
 *    colour comes within k pixels of the target or the target is thinner than k rows).
 *  - PlainHsvTracker, the reference: cv::cvtColor(HSV) + cv::inRange + cv::connectedComponentsWithStats
 *    at full resolution (src/vision/plain_hsv_tracker.cpp); the benchmark and the tests compare the two.
 *
 * Size measure: the blob's height divided by the image height, where the height is the span of the
 * rows holding at least size_min_row_pixels of its pixels (so a stray noise pixel touching its top or
 * bottom edge does not count; for clean images it is the box height). With the camera tilted down and
 * the obstacle standing on the same floor, an occluder cuts the target from the side (whole columns),
 * which shrinks its width and area but leaves its height; see docs/TRACKER.md.
 */
#include <opencv2/core.hpp>

#include <climits>
#include <cstdint>
#include <string>
#include <vector>

#include "yamabico_rl/vision/colour_threshold.h"
#include "yamabico_rl/vision/luma_edge.h"
#include "yamabico_rl/vision/tracker_config.h"
#include "yamabico_rl/vision/vision_state.h"

namespace yamabico_rl {
namespace vision {

/** @brief The target as found in one image (all zero when not visible). */
struct Detection {
  bool visible = false;      //!< a blob of the target's colour with at least min_area was found
  int image_width = 0;       //!< [px]
  int image_height = 0;      //!< [px]
  double cx = 0.0;           //!< [px] centroid column of the blob's pixels, each row filled (see the file comment)
  double cy = 0.0;           //!< [px] centroid row, the same way
  cv::Rect bbox;             //!< [px] bounding box (x, y, width, height) of the blob's pixels
  int area = 0;              //!< [px] number of pixels in the blob (all its pieces)
  int size_height = 0;       //!< [px] span of the rows with at least size_min_row_pixels pixels (usually bbox.height),
                             //!< its ends where the luma steps (luma_edge.h; BlobTracker with merging)
  double size_measure = 0.0; //!< [-] size_height / image_height: the quantity the size state is cut on
  double cx_norm = 0.0;      //!< [-] (cx + 0.5) / image_width: 0 left edge, 1 right edge
  double cy_norm = 0.0;      //!< [-] (cy + 0.5) / image_height: 0 top edge, 1 bottom edge
  double area_norm = 0.0;    //!< [-] area / (image_width * image_height)
  cv::Rect2d bbox_norm;      //!< [-] bbox divided by the image size (x, w by width; y, h by height)
  int pieces = 0;            //!< connected pieces of the colour taken together as the target (1: one blob)
};

/** @brief Fills the normalised fields and the size measure from the pixel ones (size_height included). */
void normaliseDetection(Detection& d);

/**
 * @brief The size height [px]: the span of the rows whose pixel count is at least `min_row_pixels`,
 * or of all rows when the widest has fewer than 4 * min_row_pixels. `counts[i]` is row bbox.y + i.
 */
int sizeHeight(const int* counts, int rows, int min_row_pixels);
/** @brief The rows (indices into `counts`) whose span sizeHeight() measures; {-1, -2} when none. */
RowRange sizeRows(const int* counts, int rows, int min_row_pixels);

/** @brief Smallest blob in pixels for an image size: max(1, round(min_area * width * height)). */
int minAreaPixelsFor(const TrackerConfig& c, int width, int height);

/** @brief Image checks shared by both trackers: CV_8UC3 and not empty, else std::invalid_argument. */
void checkTrackerImage(const cv::Mat& image);

/**
 * @brief The fast tracker. Not thread-safe (it keeps scratch buffers); use one per thread.
 */
class BlobTracker {
 public:
  /** @brief Checks the config (throws yamabico_rl::ParamError naming the bad key). */
  explicit BlobTracker(TrackerConfig config = TrackerConfig());

  /** @brief Replaces the config (checked first; on error the old one stays). */
  void setConfig(TrackerConfig config);
  const TrackerConfig& config() const { return config_; }
  const HsvThreshold& threshold() const { return threshold_; }

  /**
   * @brief Finds the target in a CV_8UC3 image.
   * @throws std::invalid_argument for an empty image or one that is not CV_8UC3.
   */
  Detection detect(const cv::Mat& image, Encoding encoding);
  /** @brief As above with the encoding by name; anything but "bgr8"/"rgb8" throws std::invalid_argument. */
  Detection detect(const cv::Mat& image, const std::string& encoding) { return detect(image, parseEncoding(encoding)); }

  /** @brief Grid step k of the coarse pass for an image size (config subsample, or automatic when 0). */
  int subsampleFor(int width, int height) const;
  /** @brief Smallest blob in pixels for an image size: max(1, round(min_area * width * height)). */
  int minAreaPixels(int width, int height) const;

 private:
  struct Run {
    int row;     // image row (k = 1) or grid row (k > 1)
    int x0, x1;  // [x0, x1) in pixels (k = 1) or grid cells (k > 1)
    int pixels;  // pixels of the colour the run stands for
  };
  /** Pixel count, moments, box and per-row extents of a piece (or of the target's pieces together). */
  struct Accum {
    int64_t n = 0, sx = 0, sy = 0;
    int min_x = INT_MAX, max_x = -1, min_y = INT_MAX, max_y = -1;
    // Per image row (image height entries, in the tracker's row scratch): pixels, leftmost and
    // rightmost pixel. Only `rows` is zeroed; row_x0 / row_x1 are valid where rows[y] > 0.
    int* rows = nullptr;
    int* row_x0 = nullptr;
    int* row_x1 = nullptr;

    void addRow(int y, int x0, int x1, int64_t len);  // len pixels within [x0, x1] (inclusive) of row y
    void addRun(int y, int x0, int x1);               // pixels [x0, x1) of row y
    void addBlock(int x0, int y0, int x1, int y1);    // the whole block [x0, x1) x [y0, y1)
    void add(const Accum& o);                         // another piece's pixels
    /** @param fill centre of the silhouette with each row filled between its outermost pixels */
    void toDetection(Detection& d, int min_row_pixels, bool fill) const;
  };
  /** A connected piece of the colour: its box (inclusive) and pixel count. */
  struct Piece {
    int x0, y0, x1, y1;
    int64_t n;
  };
  Detection detectFull(const cv::Mat& image, Encoding e);
  Detection detectCoarse(const cv::Mat& image, Encoding e, int k);
  /** Appends the runs of the colour on image row y (pixel units). */
  void scanRow(const cv::Mat& image, Encoding e, int y, std::vector<Run>& out);
  /** 8-connected labelling of runs sorted by row; fills parent_ with each run's root (smallest index). */
  void labelRuns(const std::vector<Run>& runs);
  /** Adds the block's pixels of the colour; returns which borders hold one (kTop, kBottom, ...). */
  unsigned addBlockPixels(const cv::Mat& image, Encoding e, int x0, int y0, int x1, int y1, Accum& acc) const;
  void growFrom(const cv::Mat& image, Encoding e, int k, int root, uint8_t mark, Accum& acc);
  /** Whether two pieces (or groups' boxes) are parts of one target (merge_gap, merge_overlap). */
  bool joinable(const Piece& a, const Piece& b) const;
  /** Whether two pieces share most rows with at most merge_gap * gap_scale columns between them. */
  bool sideBySide(const Piece& a, const Piece& b, double gap_scale) const;
  /** Groups pieces_ into targets; fills group_ (each piece's group, the index of its largest piece)
   *  and returns the group with the most pixels. */
  int groupPieces();
  /** Makes room for `slots` row scratch slots of `h` rows (before any rowsFor: they point into it). */
  void reserveRows(int slots, int h);
  /** Points acc's row arrays at scratch slot `slot` (zeroed counts for `h` rows). */
  void rowsFor(Accum& acc, int slot, int h);
  /** True for a colour fringe or JPEG ringing rather than a part of the target: a line of at most
   *  3 rows, or a hollow ring or scatter, not at the image's left or right side. */
  bool fringeLike(const Accum& a, int width) const;
  /** From the candidates in accs_: the pieces, their grouping, the target's detection (its rows carried
   *  to the image border across a highlight stripe there, highlight_edge.h). */
  Detection finish(const cv::Mat& image, Encoding e);

  TrackerConfig config_;
  HsvThreshold threshold_;
  // Scratch buffers, reused from frame to frame.
  std::vector<HsvThreshold::Span> spans_;
  std::vector<Run> pixel_runs_;
  std::vector<Run> cell_runs_;
  std::vector<int> parent_;
  std::vector<int> row_start_;    // index of the first run of each row in cell_runs_ / pixel_runs_
  std::vector<uint8_t> any_;      // (gh + 2) x (gw + 2): the block's sampled row segment has the colour
  std::vector<uint8_t> full_;     // (gh + 2) x (gw + 2): the whole segment has the colour
  std::vector<uint8_t> visited_;  // gh x gw
  std::vector<int> stack_;
  std::vector<int> row_scratch_;    // per slot: pixels, leftmost and rightmost pixel per image row
  std::vector<Accum> accs_;         // candidate pieces (grown or labelled), each with its row slot
  std::vector<Piece> pieces_, sorted_pieces_;
  std::vector<int> piece_acc_, sorted_acc_;  // piece -> index in accs_
  std::vector<int> grow_;           // coarse components to grow
  std::vector<int> piece_of_;       // run root -> index in pieces_, or -1
  std::vector<int> group_;          // piece -> group id
  std::vector<Piece> group_boxes_;
};

/**
 * @brief The plain reference pipeline: cvtColor(HSV) + inRange + connectedComponentsWithStats
 * (8-connected) at full resolution, the largest component with at least min_area.
 */
class PlainHsvTracker {
 public:
  explicit PlainHsvTracker(TrackerConfig config = TrackerConfig());
  void setConfig(TrackerConfig config);
  const TrackerConfig& config() const { return config_; }
  /** @throws std::invalid_argument as BlobTracker::detect. */
  Detection detect(const cv::Mat& image, Encoding encoding);

 private:
  TrackerConfig config_;
  cv::Mat hsv_, mask_, labels_, stats_, centroids_;
  std::vector<int> row_counts_;
};

}  // namespace vision
}  // namespace yamabico_rl
