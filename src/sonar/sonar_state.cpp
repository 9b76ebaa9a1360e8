#include "yamabico_rl/sonar/sonar_state.h"

#include <cmath>
#include <limits>
#include <string>

namespace yamabico_rl {
namespace sonar {

const char* zoneName(Zone z) { return z == Zone::kFar ? "far" : "near"; }

Readings applyReadingRules(const double* ranges, double near_threshold, double max_range) {
  Readings r;
  const float threshold = static_cast<float>(near_threshold);
  for (int i = 0; i < kFrontSonars; ++i) {
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << i);
    const double d = ranges[i];
    double used;
    if (std::isnan(d) || (std::isfinite(d) && d < 0.0)) {
      r.invalid |= bit;
      used = 0.0;
    } else if (d == -std::numeric_limits<double>::infinity()) {
      r.clamped |= bit;
      used = 0.0;
    } else if (d > max_range) {  // includes +inf
      r.clamped |= bit;
      used = max_range;
    } else {
      used = d;
    }
    r.used[i] = used;
    if (static_cast<float>(used) <= threshold) r.occupied |= bit;
  }
  return r;
}

SonarQuantizer::SonarQuantizer(KohonenMap map, const QuantizerConfig& config)
    : map_(std::move(map)), config_(config) {
  checkParams(config_);
  if (map_.inputs() != kFrontSonars)
    throw ParamError("sonar quantizer: the map has " + std::to_string(map_.inputs()) + " inputs, " +
                     std::to_string(kFrontSonars) + " are needed");
  if (!(config_.near_threshold < map_.maxRange()))
    throw ParamError("parameter 'near_threshold' = " + std::to_string(config_.near_threshold) +
                     " must be below the map's max range " + std::to_string(map_.maxRange()) + " m");
}

SonarState SonarQuantizer::quantize(const double* ranges) const {
  const Readings r = applyReadingRules(ranges, config_.near_threshold, map_.maxRange());
  SonarState s;
  s.invalid_mask = r.invalid;
  s.clamped_mask = r.clamped;
  if (r.occupied != 0) {
    s.zone = Zone::kNear;
    s.code = r.occupied;
    s.state = map_.nodeCount() + r.occupied;
    s.distance = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double x[kFrontSonars];
  for (int i = 0; i < kFrontSonars; ++i) x[i] = r.used[i] / map_.maxRange();
  const Winner w = map_.winner(x);
  s.zone = Zone::kFar;
  s.winner = w.node;
  s.state = w.node;
  s.distance = std::sqrt(w.squared_distance);
  return s;
}

}  // namespace sonar
}  // namespace yamabico_rl
