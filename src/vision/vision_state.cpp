#include "yamabico_rl/vision/vision_state.h"

#include <stdexcept>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace vision {

namespace {
const char* const kNames[kNumVisionStates] = {
    "left_small",  "left_medium",  "left_large",  "centre_small", "centre_medium", "centre_large",
    "right_small", "right_medium", "right_large", "lost_left",    "lost_right"};
const char* const kShortNames[kNumVisionStates] = {"Lt-S", "Lt-M", "Lt-Lg", "C-S",     "C-M",   "C-Lg",
                                                   "R-S",  "R-M",  "R-Lg",  "Lost-Lt", "Lost-R"};
}  // namespace

const char* stateName(int state) { return validState(state) ? kNames[state] : "invalid"; }
const char* stateShortName(int state) { return validState(state) ? kShortNames[state] : "?"; }

const char* positionName(Position p) {
  switch (p) {
    case Position::Left: return "left";
    case Position::Centre: return "centre";
    case Position::Right: return "right";
  }
  return "invalid";
}

const char* sizeName(Size s) {
  switch (s) {
    case Size::Small: return "small";
    case Size::Medium: return "medium";
    case Size::Large: return "large";
  }
  return "invalid";
}

const char* lostSideName(LostSide side) { return side == LostSide::Left ? "left" : "right"; }

int parseState(const std::string& name) {
  for (int i = 0; i < kNumVisionStates; ++i) {
    if (name == kNames[i] || name == kShortNames[i]) return i;
  }
  throw std::invalid_argument("unknown vision state '" + name + "' (expected e.g. 'centre_medium' or 'C-M')");
}

LostSide parseLostSide(const std::string& name) {
  if (name == "left") return LostSide::Left;
  if (name == "right") return LostSide::Right;
  throw std::invalid_argument("unknown lost side '" + name + "' (expected 'left' or 'right')");
}

void VisionStateConfig::check() {
  checkParams(*this);
  if (!(position_left_max < position_right_min)) {
    throw ParamError("parameter 'position_left_max' (" + std::to_string(position_left_max) +
                     ") must be smaller than 'position_right_min' (" + std::to_string(position_right_min) + ")");
  }
  if (!(size_medium_min < size_large_min)) {
    throw ParamError("parameter 'size_medium_min' (" + std::to_string(size_medium_min) +
                     ") must be smaller than 'size_large_min' (" + std::to_string(size_large_min) + ")");
  }
  if (default_lost_side != "left" && default_lost_side != "right") {
    throw ParamError("parameter 'default_lost_side' = '" + default_lost_side + "' must be 'left' or 'right'");
  }
}

VisionState::VisionState(VisionStateConfig config) { setConfig(std::move(config)); }

void VisionState::setConfig(VisionStateConfig config) {
  config.check();
  config_ = std::move(config);
  default_side_ = parseLostSide(config_.default_lost_side);
  if (!ever_seen_) lost_side_ = default_side_;
}

Position VisionState::positionFor(double x_norm) const {
  if (x_norm < config_.position_left_max) return Position::Left;
  if (x_norm > config_.position_right_min) return Position::Right;
  return Position::Centre;
}

Size VisionState::sizeFor(double size_measure) const {
  if (size_measure >= config_.size_large_min) return Size::Large;
  if (size_measure >= config_.size_medium_min) return Size::Medium;
  return Size::Small;
}

int VisionState::seenStateFor(double x_norm, double size_measure) const {
  return seenState(positionFor(x_norm), sizeFor(size_measure));
}

int VisionState::update(bool visible, double x_norm, double size_measure) {
  if (!visible) return lostState(lost_side_);
  ever_seen_ = true;
  lost_side_ = x_norm < 0.5 ? LostSide::Left : LostSide::Right;
  return seenStateFor(x_norm, size_measure);
}

void VisionState::reset() {
  ever_seen_ = false;
  lost_side_ = default_side_;
}

}  // namespace vision
}  // namespace yamabico_rl
