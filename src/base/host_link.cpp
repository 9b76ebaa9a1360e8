#include "yamabico_rl/base/host_link.h"

#include <poll.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "yamabico_rl/common/params.h"

namespace yamabico_rl {
namespace base {
namespace {

double seconds(HostLink::Clock::duration d) { return std::chrono::duration<double>(d).count(); }
HostLink::Clock::duration span(double s) {
  return std::chrono::duration_cast<HostLink::Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

void HostLinkConfig::check() {
  checkParams(*this);
  if (port.empty()) throw ParamError("parameter 'port' is empty: give the serial device (e.g. /dev/ttyUSB0)");
  if (!baudSupported(baud)) {
    throw ParamError("parameter 'baud' = " + std::to_string(baud) +
                     " is not a supported rate (9600 19200 38400 57600 115200 230400 460800 921600)");
  }
  if (cmd_period >= cmd_timeout) {
    throw ParamError("parameter 'cmd_period' (" + std::to_string(cmd_period) + " s) must be shorter than 'cmd_timeout' (" +
                     std::to_string(cmd_timeout) + " s)");
  }
  if (reconnect_min > reconnect_max) {
    throw ParamError("parameter 'reconnect_min' must not exceed 'reconnect_max'");
  }
  if (base_watchdog > 0 && base_watchdog < 2 * cmd_period) {
    throw ParamError("parameter 'base_watchdog' (" + std::to_string(base_watchdog) +
                     " s) must be 0 or at least twice 'cmd_period', else the base stops between two commands");
  }
}

const char* linkStateName(LinkState s) {
  switch (s) {
    case LinkState::kClosed: return "closed";
    case LinkState::kHandshaking: return "handshaking";
    case LinkState::kConnected: return "connected";
    case LinkState::kIncompatible: return "incompatible";
  }
  return "?";
}

HostLink::HostLink(const HostLinkConfig& config, Callbacks callbacks)
    : cfg_(config), cb_(std::move(callbacks)), epoch_(Clock::now()), backoff_(config.reconnect_min) {
  cfg_.check();
  next_open_ = epoch_;
}

HostLink::~HostLink() { shutdown(); }

uint32_t HostLink::hostMs(Clock::time_point t) const {
  return static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(t - epoch_).count());
}

double HostLink::commandAge(Clock::time_point now) const { return have_cmd_ ? seconds(now - last_cmd_time_) : -1.0; }

void HostLink::setState(LinkState s, const std::string& reason) {
  if (s == state_) return;
  state_ = s;
  if (cb_.on_state) cb_.on_state(s, reason);
}

template <class M>
void HostLink::send(const M& m) {
  if (!port_.isOpen() || port_failed_) return;
  out_.clear();
  encode(m, tx_seq_++, out_);
  std::string err;
  if (!port_.writeAll(out_.data(), out_.size(), cfg_.write_timeout, &err)) {
    // Closed by process(), never here: another thread may be waiting on the descriptor.
    port_failed_ = true;
    port_failure_ = err;
    return;
  }
  ++stats_.frames_out;
  stats_.bytes_out += out_.size();
}

WheelCmd HostLink::effectiveCommand(bool* clamped) const {
  WheelCmd c = (watchdog_ || !motors_enabled_) ? WheelCmd() : requested_;
  const int max = version_.max_wheel_speed_mm_s;
  if (max > 0 && (std::abs(c.left_mm_s) > max || std::abs(c.right_mm_s) > max)) {
    c.left_mm_s = static_cast<int16_t>(std::clamp<int>(c.left_mm_s, -max, max));
    c.right_mm_s = static_cast<int16_t>(std::clamp<int>(c.right_mm_s, -max, max));
    if (clamped) *clamped = true;
  }
  return c;
}

void HostLink::sendCommand(Clock::time_point now, bool periodic) {
  bool clamped = false;
  const WheelCmd c = effectiveCommand(&clamped);
  if (clamped) ++stats_.clamped;
  current_ = c;
  send(c);
  // The next re-send is cmd_period after this frame: after a periodic one on the grid it was due on
  // (a late process() call does not shift the phase), after an out-of-turn one from now.
  const Clock::duration period = span(cfg_.cmd_period);
  next_cmd_ = periodic ? next_cmd_ + period : now + period;
  if (next_cmd_ <= now) next_cmd_ = now + period;  // far behind (the process was stopped): no burst
  if (!port_failed_) {
    ++stats_.commands_out;
    if (cb_.on_command_sent) cb_.on_command_sent(c, Clock::now());
  }
}

void HostLink::sendMotors() {
  Motors m;
  m.enabled = motors_enabled_ ? 1 : 0;
  send(m);
}

void HostLink::setMotorsEnabled(bool enabled, Clock::time_point now) {
  if (enabled == motors_enabled_) return;
  motors_enabled_ = enabled;
  if (state_ != LinkState::kConnected) {
    if (!enabled) current_ = WheelCmd();
    return;
  }
  if (!enabled) {
    sendMotors();
    sendCommand(now);  // stop at once, also for a base that does not know MOTORS
  } else {
    sendMotors();      // the wheels move again with the next command that differs from stop
  }
}

void HostLink::sendHello(Clock::time_point now) {
  Hello h;
  h.watchdog_ms = static_cast<uint16_t>(std::lround(cfg_.base_watchdog * 1000.0));
  send(h);
  next_hello_ = now + span(cfg_.hello_period);  // HELLO is repeated until answered: no grid
}

void HostLink::sendHeartbeat(Clock::time_point now) {
  Heartbeat h;
  h.host_time_ms = hostMs(now);
  send(h);
  next_heartbeat_ += span(cfg_.heartbeat_period);  // on a fixed grid from the handshake
  if (next_heartbeat_ <= now) next_heartbeat_ = now + span(cfg_.heartbeat_period);
}

void HostLink::setCommand(const WheelCmd& cmd, Clock::time_point now) {
  requested_ = cmd;
  last_cmd_time_ = now;
  have_cmd_ = true;
  watchdog_ = false;
  if (state_ == LinkState::kConnected) {
    // A change is written at once; the same command again only feeds the watchdog (the periodic
    // re-send carries it).
    if (effectiveCommand() != current_) sendCommand(now);
  } else {
    current_ = WheelCmd();
  }
}

void HostLink::tryOpen(Clock::time_point now) {
  std::string err;
  if (!port_.open(cfg_.port, cfg_.baud, &err)) {
    ++stats_.open_failures;
    ++open_failures_in_row_;
    last_error_ = err;
    next_open_ = now + span(backoff_);
    backoff_ = std::min(2.0 * backoff_, cfg_.reconnect_max);
    if (cb_.on_open_failed) cb_.on_open_failed(err, open_failures_in_row_);
    return;
  }
  open_failures_in_row_ = 0;
  ++stats_.opens;
  port_failed_ = false;
  decoder_.clear();
  have_rx_seq_ = false;
  opened_at_ = now;
  last_byte_ = now;
  setState(LinkState::kHandshaking, "opened " + cfg_.port);
  sendHello(now);
}

void HostLink::dropPort(const std::string& reason, Clock::time_point now) {
  if (state_ == LinkState::kConnected) ++stats_.link_losses;
  port_.close();
  port_failed_ = false;
  decoder_.clear();
  last_error_ = reason;
  current_ = WheelCmd();
  next_open_ = now + span(backoff_);
  backoff_ = std::min(2.0 * backoff_, cfg_.reconnect_max);
  setState(LinkState::kClosed, reason);
}

void HostLink::readInput(Clock::time_point now) {
  uint8_t buf[1024];
  for (int round = 0; round < 64; ++round) {
    std::string err;
    const ssize_t n = port_.readAvailable(buf, sizeof buf, &err);
    if (n < 0) {
      dropPort(err, now);
      return;
    }
    if (n == 0) break;
    last_byte_ = now;
    frames_.clear();
    decoder_.feed(buf, static_cast<size_t>(n), frames_);
    for (const Frame& f : frames_) {
      handleFrame(f, now);
      if (!port_.isOpen()) return;
    }
  }
  if (decoder_.buffered() > 0 && seconds(now - last_byte_) > cfg_.frame_timeout) {
    frames_.clear();
    decoder_.finish(frames_);
    for (const Frame& f : frames_) handleFrame(f, now);
  }
}

void HostLink::handleVersion(const Version& v, uint8_t seq, Clock::time_point now) {
  version_ = v;
  if (v.major != kProtocolMajor) {
    last_error_ = "the base speaks protocol " + std::to_string(v.major) + "." + std::to_string(v.minor) +
                  ", this driver " + std::to_string(kProtocolMajor) + "." + std::to_string(kProtocolMinor);
    port_.close();
    decoder_.clear();
    next_open_ = now + span(cfg_.reconnect_max);
    setState(LinkState::kIncompatible, last_error_);
    return;
  }
  if (cb_.on_version) cb_.on_version(v);
  have_rx_seq_ = true;
  rx_seq_ = seq;
  if (state_ != LinkState::kConnected) {
    backoff_ = cfg_.reconnect_min;
    last_rx_ = now;
    setState(LinkState::kConnected, "base firmware " + std::to_string(v.fw_major) + "." + std::to_string(v.fw_minor) +
                                        "." + std::to_string(v.fw_patch) + ", protocol " + std::to_string(v.major) +
                                        "." + std::to_string(v.minor));
    // The command in force (stop unless a fresh one is waiting) at once, then the heartbeat.
    if (have_cmd_ && seconds(now - last_cmd_time_) > cfg_.cmd_timeout) watchdog_ = true;
    base_lacks_motors_ = false;
    if (!motors_enabled_) sendMotors();  // HELLO enabled them on the base
    sendCommand(now);
    next_heartbeat_ = now;
    sendHeartbeat(now);
  }
}

void HostLink::handleFrame(const Frame& f, Clock::time_point now) {
  last_rx_ = now;
  if (f.type < 0x80) {
    ++stats_.unexpected;
    return;
  }
  if (f.type == static_cast<uint8_t>(MsgType::kVersion)) {
    Version v;
    if (parse(f, v) != ParseResult::kOk) {
      ++stats_.bad_payload;
      return;
    }
    handleVersion(v, f.seq, now);
    return;
  }
  if (state_ != LinkState::kConnected) {
    ++stats_.ignored;
    return;
  }
  if (have_rx_seq_) stats_.missed += static_cast<uint8_t>(f.seq - static_cast<uint8_t>(rx_seq_ + 1));
  have_rx_seq_ = true;
  rx_seq_ = f.seq;

  switch (static_cast<MsgType>(f.type)) {
    case MsgType::kOdometry: {
      Odometry m;
      if (parse(f, m) != ParseResult::kOk) break;
      if (cb_.on_odometry) cb_.on_odometry(m, now);
      return;
    }
    case MsgType::kSonar: {
      Sonar m;
      if (parse(f, m) != ParseResult::kOk) break;
      if (m.count != version_.sonar_count) {
        // The ring the base announced is what the host publishes; another count is dropped whole.
        ++stats_.sonar_mismatch;
        return;
      }
      if (cb_.on_sonar) cb_.on_sonar(m, now);
      return;
    }
    case MsgType::kStatus: {
      Status m;
      if (parse(f, m) != ParseResult::kOk) break;
      status_ = m;
      has_status_ = true;
      if (cb_.on_status) cb_.on_status(m);
      return;
    }
    case MsgType::kHeartbeatAck: {
      HeartbeatAck m;
      if (parse(f, m) != ParseResult::kOk) break;
      stats_.rtt = (hostMs(now) - m.host_time_ms) / 1000.0;
      return;
    }
    case MsgType::kError: {
      Error m;
      if (parse(f, m) != ParseResult::kOk) break;
      ++stats_.base_errors;
      if (m.code == static_cast<uint8_t>(ErrorCode::kUnknownType) && m.type == static_cast<uint8_t>(MsgType::kMotors)) {
        base_lacks_motors_ = true;  // a 1.0 base: the stop commands alone hold the wheels
      }
      if (cb_.on_error) cb_.on_error(m);
      return;
    }
    default:
      ++stats_.unknown_type;
      return;
  }
  ++stats_.bad_payload;
}

double HostLink::process(Clock::time_point now) {
  if (port_failed_) dropPort(port_failure_, now);
  if (!port_.isOpen()) {
    if (now >= next_open_) tryOpen(now);
    if (!port_.isOpen()) return std::clamp(seconds(next_open_ - now), 0.0, 0.1);
  }
  readInput(now);
  if (port_failed_) dropPort(port_failure_, now);
  if (!port_.isOpen()) return std::clamp(seconds(next_open_ - now), 0.0, 0.1);

  Clock::time_point next = now + span(0.1);
  if (state_ == LinkState::kHandshaking) {
    if (seconds(now - opened_at_) > cfg_.handshake_timeout) {
      dropPort("no answer to HELLO from " + cfg_.port + " within " + std::to_string(cfg_.handshake_timeout) + " s",
               now);
      return std::clamp(seconds(next_open_ - now), 0.0, 0.1);
    }
    if (now >= next_hello_) sendHello(now);
    next = std::min({next, next_hello_, opened_at_ + span(cfg_.handshake_timeout)});
  } else if (state_ == LinkState::kConnected) {
    if (seconds(now - last_rx_) > cfg_.link_timeout) {
      ++stats_.link_losses;
      last_error_ = "base silent for " + std::to_string(seconds(now - last_rx_)) + " s";
      // Stop now; after the handshake the command comes back only if it is still fresh.
      current_ = WheelCmd();
      send(current_);
      setState(LinkState::kHandshaking, last_error_);
      opened_at_ = now;
      sendHello(now);
      return std::clamp(seconds(next_hello_ - now), 0.0, 0.1);
    }
    const Clock::time_point wd = last_cmd_time_ + span(cfg_.cmd_timeout);
    if (!watchdog_ && have_cmd_ && now >= wd) {
      watchdog_ = true;
      ++stats_.watchdog_stops;
      sendCommand(now);
    }
    if (now >= next_cmd_) sendCommand(now, true);
    if (now >= next_heartbeat_) sendHeartbeat(now);
    next = std::min({next, next_cmd_, next_heartbeat_, last_rx_ + span(cfg_.link_timeout)});
    if (!watchdog_ && have_cmd_) next = std::min(next, wd);
  }
  if (decoder_.buffered() > 0) next = std::min(next, last_byte_ + span(cfg_.frame_timeout));
  if (port_failed_) return 0.0;
  return std::clamp(seconds(next - now), 0.0, 0.1);
}

void HostLink::waitInput(double timeout) const {
  if (timeout <= 0) return;
  if (port_.isOpen()) {
    port_.waitReadable(timeout);
  } else {
    std::this_thread::sleep_for(span(timeout));
  }
}

void HostLink::shutdown() {
  if (port_.isOpen() && !port_failed_) {
    watchdog_ = true;
    sendCommand(Clock::now());
  }
  if (port_.isOpen()) port_.close();
  decoder_.clear();
  if (state_ == LinkState::kConnected) ++stats_.link_losses;
  setState(LinkState::kClosed, "shut down");
}

}  // namespace base
}  // namespace yamabico_rl
