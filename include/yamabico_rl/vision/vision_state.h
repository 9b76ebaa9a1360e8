#pragma once
/**
 * @file vision_state.h
 * @brief The 11 vision states of the paper (section 4.2.1), numbered and named in this one place
 * that the tracker, the policy, the tools and the docs share; and the VisionState quantiser that
 * remembers on which side the target was lost.
 *
 * Numbering (stable: Q tables are indexed by it):
 * @code
 *   index = position * 3 + size        for the 9 "seen" states
 *           position: 0 left, 1 centre, 2 right   (horizontal position of the blob's centroid)
 *           size:     0 small (far), 1 medium, 2 large (near)
 *   9  = lost_left    (not seen; last seen on the left half of the image)
 *   10 = lost_right   (not seen; last seen on the right half of the image)
 *
 *   index  name           short      index  name           short
 *   0      left_small     Lt-S       6      right_small    R-S
 *   1      left_medium    Lt-M       7      right_medium   R-M
 *   2      left_large     Lt-Lg      8      right_large    R-Lg
 *   3      centre_small   C-S        9      lost_left      Lost-Lt
 *   4      centre_medium  C-M        10     lost_right     Lost-R
 *   5      centre_large   C-Lg
 * @endcode
 * The short names follow the paper's Fig. 9 overlay (Lt / C / R, Lg / M / S).
 *
 * ROS-free, header-only apart from vision_state.cpp (names, parsing).
 */
#include <string>

namespace yamabico_rl {
namespace vision {

/** @brief Horizontal position of the target in the image. */
enum class Position : int { Left = 0, Centre = 1, Right = 2 };
/** @brief Apparent size of the target: small = far, large = near. */
enum class Size : int { Small = 0, Medium = 1, Large = 2 };
/** @brief Side on which an unseen target was lost. */
enum class LostSide : int { Left = 0, Right = 1 };

constexpr int kNumPositions = 3;
constexpr int kNumSizes = 3;
constexpr int kNumSeenStates = kNumPositions * kNumSizes;  //!< 9
constexpr int kStateLostLeft = 9;
constexpr int kStateLostRight = 10;
constexpr int kNumVisionStates = 11;

/** @brief Index of a seen state: position * 3 + size. */
constexpr int seenState(Position p, Size s) { return static_cast<int>(p) * kNumSizes + static_cast<int>(s); }
/** @brief Index of a lost state (9 or 10). */
constexpr int lostState(LostSide side) { return side == LostSide::Left ? kStateLostLeft : kStateLostRight; }
/** @brief True for 0..10. */
constexpr bool validState(int state) { return state >= 0 && state < kNumVisionStates; }
/** @brief True for the 9 states where the target is seen (0..8). */
constexpr bool isSeenState(int state) { return state >= 0 && state < kNumSeenStates; }
/** @brief Position of a seen state (undefined for lost states: check isSeenState first). */
constexpr Position statePosition(int state) { return static_cast<Position>(state / kNumSizes); }
/** @brief Size of a seen state (undefined for lost states: check isSeenState first). */
constexpr Size stateSize(int state) { return static_cast<Size>(state % kNumSizes); }

/** @brief "left_small" ... "lost_right"; "invalid" outside 0..10. */
const char* stateName(int state);
/** @brief Overlay label "Lt-S" ... "Lost-R"; "?" outside 0..10. */
const char* stateShortName(int state);
/** @brief "left", "centre", "right". */
const char* positionName(Position p);
/** @brief "small", "medium", "large". */
const char* sizeName(Size s);
/** @brief "left", "right". */
const char* lostSideName(LostSide side);
/** @brief Index of a state name ("centre_medium") or of its short name ("C-M"); throws std::invalid_argument. */
int parseState(const std::string& name);
/** @brief "left" or "right"; throws std::invalid_argument on anything else. */
LostSide parseLostSide(const std::string& name);

/**
 * @brief Thresholds that turn a detection into a state. All values are normalised so that the same
 * configuration works at any resolution. The keys are the same in config/tracker.yaml,
 * cfg/Tracker.cfg and the node's private parameters.
 */
struct VisionStateConfig {
  /** [-] centroid x / image width below which the target is "left" (pixel centres: (cx + 0.5) / width) */
  double position_left_max = 1.0 / 3.0;
  /** [-] centroid x / image width above which the target is "right"; in between it is "centre" */
  double position_right_min = 2.0 / 3.0;
  /** [-] size measure (blob height / image height) from which the target is "medium" (below: "small") */
  double size_medium_min = 0.36;
  /** [-] size measure from which the target is "large" */
  double size_large_min = 0.70;
  /** side reported ("left" or "right") while the target has never been seen */
  std::string default_lost_side = "left";

  template <class V>
  void visit(V& v) {
    v("position_left_max", position_left_max, 0.0, 1.0, "[-] normalised centroid x below which the target is left");
    v("position_right_min", position_right_min, 0.0, 1.0, "[-] normalised centroid x above which the target is right");
    v("size_medium_min", size_medium_min, 0.0, 1.0,
      "[-] size measure (blob height / image height) from which it is medium");
    v("size_large_min", size_large_min, 0.0, 1.0, "[-] size measure from which it is large");
    v("default_lost_side", default_lost_side, 0, 0, "left or right: lost side before the target was ever seen");
  }
  /** @brief Range checks and the relations between fields; throws yamabico_rl::ParamError. */
  void check();
};

/**
 * @brief Quantises detections into the 11 states and keeps the lost-side memory.
 *
 * Position: left if x < position_left_max, right if x > position_right_min, else centre, where x is
 * the normalised centroid. Size: large if s >= size_large_min, medium if s >= size_medium_min, else
 * small, where s is the size measure. When the target is not seen the state is lost_left or
 * lost_right after the side of the image (x < 0.5 or not) where it was seen last, or
 * default_lost_side before it was ever seen (and after reset()).
 */
class VisionState {
 public:
  /** @brief Checks the config (throws yamabico_rl::ParamError). */
  explicit VisionState(VisionStateConfig config = VisionStateConfig());

  /** @brief Replaces the thresholds (checked); the lost-side memory is kept. */
  void setConfig(VisionStateConfig config);
  const VisionStateConfig& config() const { return config_; }

  /**
   * @brief The state for one frame, updating the memory.
   * @param visible whether the target is seen
   * @param x_norm normalised centroid x [-] (0 left edge, 1 right edge); ignored when not visible
   * @param size_measure [-] blob height / image height; ignored when not visible
   */
  int update(bool visible, double x_norm, double size_measure);

  /** @brief The seen state for a centroid and size, without touching the memory. */
  int seenStateFor(double x_norm, double size_measure) const;
  Position positionFor(double x_norm) const;
  Size sizeFor(double size_measure) const;

  /** @brief Side reported if the target is not seen now. */
  LostSide lostSide() const { return lost_side_; }
  /** @brief True once update() has seen the target (since construction or reset()). */
  bool everSeen() const { return ever_seen_; }
  /** @brief Forgets where the target was seen (start of an episode). */
  void reset();

 private:
  VisionStateConfig config_;
  LostSide default_side_ = LostSide::Left;
  LostSide lost_side_ = LostSide::Left;
  bool ever_seen_ = false;
};

}  // namespace vision
}  // namespace yamabico_rl
