#include "yamabico_rl/learning/episode_log.h"

#include <iomanip>
#include <sstream>

namespace yamabico_rl {
namespace learning {

const char* const kCurveHeader = "episode,full_task,start_distance,outcome,steps,decisions,temperature,window_success,wall_s";

EpisodeLog::EpisodeLog(int window, double target_success, long long max_episodes)
    : window_size_(window < 1 ? 1 : window), target_(target_success), max_episodes_(max_episodes) {}

const CurvePoint& EpisodeLog::add(CurvePoint p, bool counts) {
  const sim::Outcome outcome = static_cast<sim::Outcome>(p.outcome);
  switch (outcome) {
    case sim::Outcome::Success: ++successes_; break;
    case sim::Outcome::Collision: ++collisions_; break;
    case sim::Outcome::Timeout: ++timeouts_; break;
    default: ++resets_; break;
  }
  if (counts) {
    const bool success = outcome == sim::Outcome::Success;
    ++counted_;
    window_.push_back(success);
    window_successes_ += success;
    if (static_cast<int>(window_.size()) > window_size_) {
      window_successes_ -= window_.front();
      window_.pop_front();
    }
  }
  p.window_success = windowSuccess();
  if (counts && windowSize() == window_size_ && p.window_success > best_) {
    best_ = p.window_success;
    best_episode_ = p.episode;
    best_wall_ = p.wall_s;
  }
  if (windowSize() == window_size_ && static_cast<double>(window_successes_) / window_size_ > target_) reached_ = true;
  curve_.push_back(p);
  return curve_.back();
}

double EpisodeLog::windowSuccess() const {
  return window_.empty() ? 0.0 : static_cast<double>(window_successes_) / static_cast<double>(window_.size());
}

bool EpisodeLog::done() const { return reached_ || (max_episodes_ > 0 && episodes() >= max_episodes_); }

std::string EpisodeLog::curveCsv() const {
  std::ostringstream csv;
  csv << kCurveHeader << "\n";
  for (const CurvePoint& p : curve_) {
    csv << p.episode << "," << p.full_task << "," << std::setprecision(4) << p.start_distance << "," << p.outcome << ","
        << p.steps << "," << p.decisions << "," << p.temperature << "," << p.window_success << ","
        << std::setprecision(6) << p.wall_s << "\n";
  }
  return csv.str();
}

nlohmann::json EpisodeLog::summary() const {
  return nlohmann::json{{"episodes", episodes()},
                        {"full_task_episodes", counted()},
                        {"successes", successes_},
                        {"collisions", collisions_},
                        {"timeouts", timeouts_},
                        {"resets", resets_},
                        {"success_rate", windowSuccess()},
                        {"window", windowSize()},
                        {"best_success_rate", best_},
                        {"best_episode", best_episode_},
                        {"best_wall_s", best_wall_},
                        {"reached_target", reached_}};
}

}  // namespace learning
}  // namespace yamabico_rl
