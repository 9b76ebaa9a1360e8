#pragma once
/**
 * @file baseline.h
 * @brief The "conventional" controller the paper argues against: a hand-written behaviour with an a
 * priori choice of which sensor serves which subtask, switched by a rule.
 *
 *  - Obstacle avoidance uses the sonars only: when something is closer than avoid_distance in the
 *    front cone (sonars at -30, 0, +30 deg) or closer than side_distance at +-60 deg, the robot turns
 *    in place towards the more open side (backing up first when closer than backup_distance ahead),
 *    keeping the direction it chose until the way is clear, and then drives straight for clear_periods
 *    control periods to get past.
 *  - Target approach uses the camera only: veer towards the target when it is off centre, turn in
 *    place when it is far off centre, drive straight when it is centred.
 *  - Search uses the camera and the memory of where the target was last seen: turn in place towards
 *    that side (left before it was ever seen); after search_periods periods of turning without seeing
 *    it (it is hidden behind the obstacle), drive straight for wander_periods periods (avoidance still
 *    on) and search again from there.
 * The rule: avoidance wins whenever it triggers, except when what the front sonars see is the target:
 * the camera sees it centred and its range estimated from its apparent width (the designer knows the
 * target's diameter and the camera's field of view) agrees with the front sonar range within
 * target_margin.
 */
#include "yamabico_rl/learning/episode.h"

namespace yamabico_rl {
namespace learning {

struct BaselineConfig {
  double avoid_distance = 0.25;   //!< [m] front-cone trigger
  double side_distance = 0.28;    //!< [m] +-60 deg trigger
  double backup_distance = 0.08;  //!< [m] back up when this close ahead
  int clear_periods = 12;         //!< straight periods after an avoidance turn
  double centre_band = 0.10;      //!< [-] |x_norm - 0.5| below which the target counts as centred
  double turn_band = 0.30;        //!< [-] |x_norm - 0.5| above which the robot turns in place towards it
  double target_diameter = 0.40;  //!< [m] known to the designer
  double camera_hfov_deg = 60.0;  //!< [deg] known to the designer
  double camera_ahead = 0.15;     //!< [m] camera ahead of the robot centre
  double sonar_ring_radius = 0.20;//!< [m] sonars on a circle of this radius around the centre
  double target_margin = 0.20;    //!< [m] a front reading this close to the target's estimated range is the target
  int search_periods = 25;        //!< turning periods without seeing the target before a wander leg
  int wander_periods = 25;        //!< straight periods of a wander leg

  template <class V>
  void visit(V& v) {
    v("avoid_distance", avoid_distance, 0.0, 5.0, "[m] front-cone avoidance trigger");
    v("side_distance", side_distance, 0.0, 5.0, "[m] side avoidance trigger");
    v("backup_distance", backup_distance, 0.0, 5.0, "[m] back up when this close ahead");
    v("clear_periods", clear_periods, 0, 1000, "straight periods after avoiding");
    v("centre_band", centre_band, 0.0, 0.5, "[-] half-width of the centred band");
    v("turn_band", turn_band, 0.0, 0.5, "[-] offset beyond which the robot turns in place");
    v("target_diameter", target_diameter, 0.01, 10.0, "[m] target diameter");
    v("camera_hfov_deg", camera_hfov_deg, 1.0, 179.0, "[deg] camera field of view");
    v("camera_ahead", camera_ahead, -1.0, 1.0, "[m] camera ahead of the robot centre");
    v("sonar_ring_radius", sonar_ring_radius, 0.0, 2.0, "[m] sonar ring radius");
    v("target_margin", target_margin, 0.0, 5.0, "[m] sonar/vision range agreement that marks the target");
    v("search_periods", search_periods, 1, 100000, "turning periods before a wander leg");
    v("wander_periods", wander_periods, 0, 100000, "straight periods of a wander leg");
  }
};

class BaselineController : public Controller {
 public:
  explicit BaselineController(const BaselineConfig& c = BaselineConfig(), int first_sonar = 0)
      : c_(c), first_(first_sonar) {}
  void reset() override;
  int act(const Observation& obs, std::mt19937_64& rng) override;

  /**
   * @brief [m] The front sonar range at which the target would be read, estimated from its apparent
   * width; negative when it cannot be estimated (not seen, or cut by the image border).
   */
  double targetSonarRange(const vision::Detection& d) const;

 private:
  BaselineConfig c_;
  int first_;
  int clear_ = 0;
  int turn_dir_ = 0;       //!< +1 left, -1 right while avoiding; 0 otherwise
  int search_ = 0;         //!< periods turned while searching
  int wander_ = 0;         //!< straight periods left in a wander leg
};

}  // namespace learning
}  // namespace yamabico_rl
