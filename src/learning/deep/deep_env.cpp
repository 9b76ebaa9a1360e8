#include "yamabico_rl/learning/deep/deep_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "yamabico_rl/learning/state_space.h"

namespace yamabico_rl {
namespace learning {
namespace deep {

int firstFrontSonar(const sim::SimConfig& sim) {
  // sonar i looks at first_angle + i * spacing; the front seven span -90 ... +90 deg
  const double k = (-90.0 - sim.sonar.first_angle_deg) / sim.sonar.spacing_deg;
  const int first = static_cast<int>(std::lround(k));
  if (std::fabs(k - first) > 1e-6 || first < 0 || first + kFrontSonars > sim.sonar.count) {
    throw ParamError("the deep learner reads the 7 sonars from -90 to +90 deg: sonar/first_angle_deg, spacing_deg and count do not give them");
  }
  return first;
}

int decisionLimit(const sim::SimConfig& sim, const DqnConfig& dqn) {
  return (sim.max_steps + dqn.action_repeat - 1) / dqn.action_repeat;
}

DeepPerception::DeepPerception(const sim::SimConfig& sim, const vision::TrackerConfig& tracker,
                               const ObservationConfig& obs, int decision_limit)
    : tracker_(tracker), vision_state_(tracker.state), encoder_(obs, sim.sonar.max_range, decision_limit),
      first_sonar_(firstFrontSonar(sim)) {}

void DeepPerception::reset() {
  vision_state_.reset();
  encoder_.reset();
}

void DeepPerception::observe(sim::World& world, int last_action, float* out) {
  world.render(image_);
  world.sonarRanges(ranges_);
  observe(image_, ranges_, last_action, out);
}

void DeepPerception::observe(const cv::Mat& bgr, const std::vector<double>& ranges, int last_action, float* out) {
  if (static_cast<int>(ranges.size()) < first_sonar_ + kFrontSonars) {
    throw std::invalid_argument("the deep perception needs at least " + std::to_string(first_sonar_ + kFrontSonars) + " sonar ranges");
  }
  detection_ = tracker_.detect(bgr, vision::Encoding::Bgr8);
  vision_state_id_ = vision_state_.update(detection_.visible, detection_.cx_norm, detection_.size_measure);
  SensorFrame f;
  f.detection = detection_;
  f.vision_state = vision_state_id_;
  f.front_ranges = ranges.data() + first_sonar_;
  f.image = &bgr;
  encoder_.observe(f, last_action, out);
}

DeepEnv::DeepEnv(const sim::SimConfig& sim, const vision::TrackerConfig& tracker, const DeepConfig& deep)
    : world_(sim), perception_(sim, tracker, deep.observation, decisionLimit(sim, deep.dqn)), dqn_(deep.dqn) {
  obs_.assign(static_cast<size_t>(perception_.layout().size()), 0.0f);
}

void DeepEnv::begin(const sim::Scenario& s) {
  world_.reset(s);
  perception_.reset();
  last_action_ = -1;
  result_ = EpisodeResult();
  const sim::SimConfig& c = world_.config();
  result_.shortest = std::max(1e-6, std::hypot(s.target_x - s.robot.x, s.target_y - s.robot.y) -
                                        c.field.target_diameter / 2 - c.robot.length / 2);
  last_pose_ = world_.robotPose();
  perception_.observe(world_, last_action_, obs_.data());
}

DecisionResult DeepEnv::step(int action) {
  const sim::WheelLevels levels = actionLevels(action);
  DecisionResult d;
  sim::StepResult r;
  do {
    r = world_.step(levels);
    ++d.periods;
    const sim::Pose2D p = world_.robotPose();
    result_.path_length += std::hypot(p.x - last_pose_.x, p.y - last_pose_.y);
    last_pose_ = p;
  } while (r.outcome == sim::Outcome::None && d.periods < dqn_.action_repeat);
  last_action_ = action;
  ++result_.decisions;
  result_.steps = world_.steps();
  perception_.observe(world_, last_action_, obs_.data());
  d.outcome = r.outcome;
  d.reward = r.outcome == sim::Outcome::Success ? 1.0f : 0.0f;
  if (r.outcome == sim::Outcome::Success || r.outcome == sim::Outcome::Collision) {
    d.end = StepEnd::Terminal;
  } else if (r.outcome != sim::Outcome::None) {
    d.end = dqn_.timeout_terminal ? StepEnd::Terminal : StepEnd::Truncated;
  }
  if (r.outcome != sim::Outcome::None) {
    result_.outcome = r.outcome;
    result_.touched_wall = r.touched_wall;
    result_.touched_obstacle = r.touched_obstacle;
  }
  return d;
}

EpisodeResult runGreedyEpisode(DeepEnv& env, QFunction& q, unsigned mask, const sim::Scenario& s, double epsilon,
                               std::mt19937_64* rng) {
  env.begin(s);
  std::vector<int> allowed;
  for (int a = 0; a < kNumActions; ++a) {
    if (mask & (1u << a)) allowed.push_back(a);
  }
  while (true) {
    int a;
    if (epsilon > 0.0 && rng && std::uniform_real_distribution<double>(0.0, 1.0)(*rng) < epsilon) {
      a = allowed[std::uniform_int_distribution<size_t>(0, allowed.size() - 1)(*rng)];
    } else {
      a = q.greedy(env.obs().data(), mask);
    }
    if (env.step(a).outcome != sim::Outcome::None) break;
  }
  return env.result();
}

}  // namespace deep
}  // namespace learning
}  // namespace yamabico_rl
