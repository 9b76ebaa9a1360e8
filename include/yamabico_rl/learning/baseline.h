#pragma once
/**
 * @file baseline.h
 * @brief The "conventional" controller the paper argues against: a hand-written behaviour with an a
 * priori choice of which sensor serves which subtask, switched by a rule.
 *
 *  - Obstacle avoidance uses the sonars only: when something is closer than avoid_distance in the
 *    front cone (sonars at -30, 0, +30 deg) or closer than side_distance at +-60 deg, the robot turns
 *    in place towards the more open side (backing up first when closer than backup_distance ahead),
 *    and then keeps driving straight for clear_periods control periods to get past.
 *  - Target approach uses the camera only: turn towards the target's side until it is centred, then
 *    drive forward; when the target is lost, turn in place towards the side it was lost on.
 * The rule: avoidance wins whenever it triggers, except when the camera sees the target large and
 * centred (then what the sonars see ahead is the target, and the robot drives on).
 */
#include "yamabico_rl/learning/episode.h"

namespace yamabico_rl {
namespace learning {

struct BaselineConfig {
  double avoid_distance = 0.30;   //!< [m] front-cone trigger
  double side_distance = 0.22;    //!< [m] +-60 deg trigger
  double backup_distance = 0.12;  //!< [m] back up when this close ahead
  int clear_periods = 4;          //!< straight periods after an avoidance turn
  double centre_band = 0.12;      //!< [-] |x_norm - 0.5| below which the target counts as centred

  template <class V>
  void visit(V& v) {
    v("avoid_distance", avoid_distance, 0.0, 5.0, "[m] front-cone avoidance trigger");
    v("side_distance", side_distance, 0.0, 5.0, "[m] side avoidance trigger");
    v("backup_distance", backup_distance, 0.0, 5.0, "[m] back up when this close ahead");
    v("clear_periods", clear_periods, 0, 1000, "straight periods after avoiding");
    v("centre_band", centre_band, 0.0, 0.5, "[-] half-width of the centred band");
  }
};

class BaselineController : public Controller {
 public:
  explicit BaselineController(const BaselineConfig& c = BaselineConfig(), int first_sonar = 0)
      : c_(c), first_(first_sonar) {}
  void reset() override { clear_ = 0; avoiding_ = false; }
  int act(const Observation& obs, std::mt19937_64& rng) override;

 private:
  BaselineConfig c_;
  int first_;
  int clear_ = 0;
  bool avoiding_ = false;
};

}  // namespace learning
}  // namespace yamabico_rl
