#include "yamabico_rl/base/emulator.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "yamabico_rl/common/params.h"
#include "yamabico_rl/common/seeds.h"

namespace yamabico_rl {
namespace base {
namespace {

// Derived stream of the fault injection (seeds.h lists the project's streams; this one is the emulator's).
constexpr uint64_t kStreamEmulatorFaults = 20;

double seconds(BaseEmulator::Clock::duration d) { return std::chrono::duration<double>(d).count(); }
BaseEmulator::Clock::duration span(double s) {
  return std::chrono::duration_cast<BaseEmulator::Clock::duration>(std::chrono::duration<double>(s));
}

int32_t wrapTicks(double ticks) {
  return static_cast<int32_t>(static_cast<uint32_t>(static_cast<int64_t>(std::llround(ticks))));
}

int16_t mmPerSecond(double v) { return static_cast<int16_t>(std::clamp(std::lround(v * 1000.0), -32767L, 32767L)); }

}  // namespace

void EmulatorConfig::check() {
  checkParams(*this);
  if (drop_prob + bad_crc_prob + truncate_prob > 1.0) {
    throw ParamError("parameters 'faults/drop_prob' + 'faults/bad_crc_prob' + 'faults/truncate_prob' exceed 1");
  }
  if (max_wheel_speed * 1000.0 > 32767.0) throw ParamError("parameter 'max_wheel_speed' exceeds 32.767 m/s");
}

BaseEmulator::BaseEmulator(const EmulatorConfig& config, const sim::SimConfig& sim_config, Callbacks callbacks)
    : cfg_(config), sim_cfg_(sim_config), cb_(std::move(callbacks)) {
  cfg_.check();
  sim_cfg_.check();
  if (sim_cfg_.sonar.count > static_cast<int>(kMaxSonars)) {
    throw ParamError("parameter 'sonar/count' = " + std::to_string(sim_cfg_.sonar.count) +
                     ": one SONAR frame carries at most " + std::to_string(kMaxSonars));
  }
  if (sim_cfg_.robot.wheel_speed > cfg_.max_wheel_speed) {
    throw ParamError("parameter 'robot/wheel_speed' exceeds 'max_wheel_speed'");
  }
  world_ = std::make_unique<sim::World>(sim_cfg_);
  if (!cfg_.scenario_file.empty()) scenarios_ = sim::loadScenarios(cfg_.scenario_file, sim_cfg_);
  fault_rng_.seed(streamSeed(static_cast<uint64_t>(sim_cfg_.seed), 0, kStreamEmulatorFaults));
  epoch_ = Clock::now();
  next_physics_ = next_odom_ = next_sonar_ = next_status_ = epoch_;
  last_host_frame_ = last_cmd_ = last_byte_ = epoch_;
  watchdog_ = cfg_.default_watchdog;
  placeScenario(nextScenario());
}

BaseEmulator::~BaseEmulator() { pty_.close(); }

void BaseEmulator::open() {
  pty_.open(cfg_.link);
  decoder_.clear();
}

void BaseEmulator::close() {
  if (!pty_.isOpen()) return;
  ++stats_.disconnects;
  pty_.close();
  decoder_.clear();
  session_ = false;
  setLevels(sim::WheelLevels(), Clock::now());
}

uint32_t BaseEmulator::baseMs(Clock::time_point t) const {
  return static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(t - epoch_).count());
}

uint16_t BaseEmulator::flags() const {
  uint16_t f = 0;
  if (levels_.left != 0 || levels_.right != 0) f |= Status::kMotorsOn;
  if (watchdog_stopped_) f |= Status::kWatchdog;
  if (session_) f |= Status::kHostSession;
  if (bumper_) f |= Status::kBumper;
  if (!motors_enabled_) f |= Status::kMotorsDisabled;
  return f;
}

sim::Scenario BaseEmulator::nextScenario() {
  if (scenarios_.empty()) {
    return sim::ScenarioGenerator(sim_cfg_, streamSeed(static_cast<uint64_t>(sim_cfg_.seed), episode_, kStreamScenario))
        .next();
  }
  const sim::Scenario s = scenarios_[next_scenario_];
  next_scenario_ = (next_scenario_ + 1) % scenarios_.size();
  return s;
}

void BaseEmulator::startNextScenario() {
  if (world_->outcome() == sim::Outcome::None) endEpisode(sim::Outcome::Reset);
  placeScenario(nextScenario());  // drawn for the episode that now begins
}

void BaseEmulator::startScenario(const sim::Scenario& s) {
  if (world_->outcome() == sim::Outcome::None) endEpisode(sim::Outcome::Reset);
  placeScenario(s);
}

void BaseEmulator::placeScenario(const sim::Scenario& s) {
  world_->reset(s);
  origin_ = s.robot;
  physics_in_period_ = 0;
  if (cb_.on_episode_start) cb_.on_episode_start(episode_, s);
}

void BaseEmulator::endEpisode(sim::Outcome outcome) {
  if (cb_.on_episode_end) {
    cb_.on_episode_end(episode_, outcome, world_->steps(), world_->episodeTime(), world_->scenario());
  }
  ++stats_.episodes;
  if (outcome == sim::Outcome::Success) ++stats_.successes;
  ++episode_;
}

void BaseEmulator::setLevels(const sim::WheelLevels& l, Clock::time_point now) {
  if (l == levels_) return;
  levels_ = l;
  if (cb_.on_motors) cb_.on_motors(l, now);
}

void BaseEmulator::writeBytes(const std::vector<uint8_t>& bytes) {
  std::string err;
  const ssize_t w = pty_.writeSome(bytes.data(), bytes.size(), &err);
  const size_t done = w > 0 ? static_cast<size_t>(w) : 0;
  stats_.bytes_out += done;
  stats_.overflow_bytes += bytes.size() - done;
}

template <class M>
void BaseEmulator::send(const M& m) {
  if (!pty_.isOpen() || silent_) return;
  out_.clear();
  encode(m, tx_seq_++, out_);
  if (cfg_.faults_enabled && session_) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(fault_rng_) < cfg_.garbage_prob) {
      std::uniform_int_distribution<int> len(1, cfg_.garbage_max_bytes);
      std::uniform_int_distribution<int> byte(0, 254);
      std::vector<uint8_t> g(static_cast<size_t>(len(fault_rng_)));
      for (uint8_t& b : g) {
        const int v = byte(fault_rng_);
        b = static_cast<uint8_t>(v >= kSync1 ? v + 1 : v);  // every value but the sync byte
      }
      stats_.injected_garbage_bytes += g.size();
      ++stats_.injected_garbage_bursts;
      writeBytes(g);
    }
    const double r = u(fault_rng_);
    if (r < cfg_.drop_prob) {
      ++stats_.injected_dropped;
      return;
    }
    if (r < cfg_.drop_prob + cfg_.bad_crc_prob) {
      out_[out_.size() - 2] ^= static_cast<uint8_t>(1 + fault_rng_() % 255);
      ++stats_.injected_bad_crc;
      writeBytes(out_);
      return;
    }
    if (r < cfg_.drop_prob + cfg_.bad_crc_prob + cfg_.truncate_prob) {
      out_.resize(1 + fault_rng_() % (out_.size() - 1));
      ++stats_.injected_truncated;
      writeBytes(out_);
      return;
    }
  }
  ++stats_.frames_out;
  writeBytes(out_);
}

void BaseEmulator::sendError(ErrorCode code, const Frame& f) {
  Error e;
  e.code = static_cast<uint8_t>(code);
  e.type = f.type;
  e.seq = f.seq;
  last_error_ = e.code;
  ++stats_.errors_sent;
  send(e);
}

void BaseEmulator::applyCommand(const WheelCmd& c, Clock::time_point now) {
  // The emulated motors have the simulator's three levels: the nearest one to each speed.
  const double half = 500.0 * sim_cfg_.robot.wheel_speed;
  const auto level = [half](int mm) { return mm > half ? 1 : (mm < -half ? -1 : 0); };
  last_cmd_ = now;
  watchdog_stopped_ = false;
  ++stats_.commands;
  if (!motors_enabled_) return;  // disabled by MOTORS: the wheels stay stopped
  setLevels(sim::WheelLevels{level(c.left_mm_s), level(c.right_mm_s)}, now);
}

void BaseEmulator::handleFrame(const Frame& f, Clock::time_point now) {
  if (f.type >= 0x80) return;  // our own kind of frame echoed back: not for us
  last_host_frame_ = now;
  switch (static_cast<MsgType>(f.type)) {
    case MsgType::kHello: {
      Hello h;
      if (parse(f, h) != ParseResult::kOk) return sendError(ErrorCode::kBadLength, f);
      if (h.major != kProtocolMajor) {
        // Answer anyway, so that the host can tell what this base speaks.
        Version v;
        v.sonar_count = static_cast<uint8_t>(sim_cfg_.sonar.count);
        send(v);
        return sendError(ErrorCode::kVersion, f);
      }
      watchdog_ = h.watchdog_ms > 0 ? h.watchdog_ms / 1000.0 : cfg_.default_watchdog;
      if (!session_) ++stats_.hellos;
      session_ = true;
      watchdog_stopped_ = false;
      motors_enabled_ = true;  // a new session starts with the motors enabled (and stopped)
      last_cmd_ = now;
      setLevels(sim::WheelLevels(), now);
      Version v;
      v.fw_major = 1;
      v.fw_minor = 0;
      v.fw_patch = 0;
      v.sonar_count = static_cast<uint8_t>(sim_cfg_.sonar.count);
      v.watchdog_ms = static_cast<uint16_t>(std::lround(watchdog_ * 1000.0));
      v.ticks_per_metre = static_cast<uint32_t>(cfg_.ticks_per_metre);
      v.max_wheel_speed_mm_s = static_cast<uint16_t>(std::lround(cfg_.max_wheel_speed * 1000.0));
      v.odom_rate_hz = static_cast<uint8_t>(std::lround(cfg_.odom_rate));
      v.sonar_rate_hz = static_cast<uint8_t>(std::lround(cfg_.sonar_rate));
      v.status_rate_hz = static_cast<uint8_t>(std::lround(cfg_.status_rate));
      send(v);
      next_odom_ = next_sonar_ = next_status_ = now;
      return;
    }
    case MsgType::kHeartbeat: {
      Heartbeat h;
      if (parse(f, h) != ParseResult::kOk) return sendError(ErrorCode::kBadLength, f);
      if (!session_) return sendError(ErrorCode::kNotReady, f);
      HeartbeatAck a;
      a.host_time_ms = h.host_time_ms;
      a.base_time_ms = baseMs(now);
      send(a);
      return;
    }
    case MsgType::kWheelCmd: {
      WheelCmd c;
      if (parse(f, c) != ParseResult::kOk) return sendError(ErrorCode::kBadLength, f);
      if (!session_) return sendError(ErrorCode::kNotReady, f);
      if (cb_.on_command) cb_.on_command(c, now);
      const int max = static_cast<int>(std::lround(cfg_.max_wheel_speed * 1000.0));
      if (std::abs(c.left_mm_s) > max || std::abs(c.right_mm_s) > max) {
        setLevels(sim::WheelLevels(), now);
        return sendError(ErrorCode::kBadValue, f);
      }
      applyCommand(c, now);
      return;
    }
    case MsgType::kMotors: {
      Motors m;
      if (parse(f, m) != ParseResult::kOk) return sendError(ErrorCode::kBadLength, f);
      if (!session_) return sendError(ErrorCode::kNotReady, f);
      if (m.enabled > 1) return sendError(ErrorCode::kBadValue, f);
      motors_enabled_ = m.enabled == 1;
      ++stats_.motor_switches;
      if (!motors_enabled_) setLevels(sim::WheelLevels(), now);
      return;
    }
    default:
      return sendError(ErrorCode::kUnknownType, f);
  }
}

void BaseEmulator::readInput(Clock::time_point now) {
  uint8_t buf[1024];
  for (int round = 0; round < 64; ++round) {
    std::string err;
    const ssize_t n = pty_.readAvailable(buf, sizeof buf, &err);
    if (n <= 0) break;
    last_byte_ = now;
    if (silent_) continue;  // a hung base: input read and thrown away
    frames_.clear();
    decoder_.feed(buf, static_cast<size_t>(n), frames_);
    for (const Frame& f : frames_) handleFrame(f, now);
  }
  if (decoder_.buffered() > 0 && seconds(now - last_byte_) > cfg_.frame_timeout) {
    frames_.clear();
    decoder_.finish(frames_);
    for (const Frame& f : frames_) handleFrame(f, now);
  }
}

void BaseEmulator::stepPhysics(Clock::time_point now) {
  const double dt = sim_cfg_.physics_dt;
  if (seconds(now - next_physics_) > 0.5) {
    // Far behind (the process was stopped): do not replay the lost time.
    const auto lost = static_cast<uint64_t>(seconds(now - next_physics_) / dt);
    stats_.skipped_steps += lost;
    next_physics_ += span(lost * dt);
  }
  while (next_physics_ <= now) {
    next_physics_ += span(dt);
    if (world_->outcome() != sim::Outcome::None) continue;  // waiting for a reset
    world_->physicsStep(levels_);
    ++stats_.physics_steps;
    double l, r;
    world_->wheelSpeeds(l, r);
    enc_left_ += l * dt * cfg_.ticks_per_metre;
    enc_right_ += r * dt * cfg_.ticks_per_metre;
    if (++physics_in_period_ >= sim_cfg_.physicsStepsPerControl()) {
      physics_in_period_ = 0;
      const sim::StepResult res = world_->endControlPeriod();
      bumper_ = res.touched_obstacle || res.touched_wall || res.touched_target;
      if (res.outcome != sim::Outcome::None) {
        endEpisode(res.outcome);
        if (cfg_.auto_reset) placeScenario(nextScenario());
      }
    }
  }
}

void BaseEmulator::sendPeriodic(Clock::time_point now) {
  if (!session_) return;
  const uint16_t fl = flags();
  if (now >= next_status_ || fl != last_flags_) {
    Status s;
    s.base_time_ms = baseMs(now);
    s.flags = fl;
    s.battery_mv = static_cast<uint16_t>(std::lround(cfg_.battery_voltage * 1000.0));
    const DecoderStats& d = decoder_.stats();
    s.rx_frames = static_cast<uint32_t>(d.frames);
    s.rx_bad_crc = static_cast<uint32_t>(d.bad_crc);
    s.rx_truncated = static_cast<uint32_t>(d.truncated);
    s.rx_oversized = static_cast<uint32_t>(d.oversized);
    s.rx_garbage_bytes = static_cast<uint32_t>(d.garbage_bytes);
    s.last_error = last_error_;
    send(s);
    last_flags_ = fl;
    next_status_ = now + span(1.0 / cfg_.status_rate);
  }
  if (now >= next_odom_) {
    Odometry o;
    o.base_time_ms = baseMs(now);
    o.left_ticks = wrapTicks(enc_left_);
    o.right_ticks = wrapTicks(enc_right_);
    double l, r;
    world_->wheelSpeeds(l, r);
    o.left_mm_s = mmPerSecond(l);
    o.right_mm_s = mmPerSecond(r);
    send(o);
    next_odom_ = std::max(next_odom_ + span(1.0 / cfg_.odom_rate), now);
  }
  if (now >= next_sonar_) {
    Sonar s;
    s.base_time_ms = baseMs(now);
    world_->sonarRanges(ranges_);
    s.count = static_cast<uint8_t>(ranges_.size());
    for (size_t i = 0; i < ranges_.size(); ++i) {
      const double r = ranges_[i];
      if (!std::isfinite(r)) {
        s.range_mm[i] = Sonar::kFault;
      } else if (r >= sim_cfg_.sonar.max_range - 1e-6) {
        s.range_mm[i] = Sonar::kNoEcho;
      } else {
        s.range_mm[i] = static_cast<uint16_t>(std::clamp(std::lround(r * 1000.0), 0L, 0xFFFDL));
      }
    }
    send(s);
    next_sonar_ = std::max(next_sonar_ + span(1.0 / cfg_.sonar_rate), now);
  }
}

double BaseEmulator::process(Clock::time_point now) {
  if (pty_.isOpen()) readInput(now);
  if (session_ && seconds(now - last_host_frame_) > cfg_.host_timeout) {
    session_ = false;
    ++stats_.session_timeouts;
    setLevels(sim::WheelLevels(), now);
  }
  if (session_ && !watchdog_stopped_ && seconds(now - last_cmd_) > watchdog_) {
    watchdog_stopped_ = true;
    if (levels_.left != 0 || levels_.right != 0) ++stats_.watchdog_stops;
    setLevels(sim::WheelLevels(), now);
  }
  stepPhysics(now);
  if (pty_.isOpen()) sendPeriodic(now);

  Clock::time_point next = std::min(next_physics_, now + span(0.1));
  if (session_) {
    next = std::min({next, next_odom_, next_sonar_, next_status_});
    if (!watchdog_stopped_) next = std::min(next, last_cmd_ + span(watchdog_));
  }
  if (decoder_.buffered() > 0) next = std::min(next, last_byte_ + span(cfg_.frame_timeout));
  return std::clamp(seconds(next - now), 0.0, 0.1);
}

void BaseEmulator::waitInput(double timeout) const {
  if (timeout <= 0) return;
  if (pty_.isOpen()) {
    pollfd p{pty_.fd(), POLLIN, 0};
    ::poll(&p, 1, static_cast<int>(std::ceil(timeout * 1000.0)));
  } else {
    std::this_thread::sleep_for(span(timeout));
  }
}

}  // namespace base
}  // namespace yamabico_rl
