#pragma once
/**
 * @file host_link.h
 * @brief The host side of the protocol (docs/PROTOCOL.md) over a serial port: handshake, periodic
 * wheel commands and heartbeats, the command watchdog, link supervision and reconnection with
 * bounded backoff. ROS-free: the yamabico_base node is a thin wrapper around it.
 *
 * Link states: kClosed (port not open; reopened after a backoff that doubles from reconnect_min to
 * reconnect_max), kHandshaking (HELLO sent every hello_period, waiting for VERSION; after
 * handshake_timeout the port is closed and reopened), kConnected (VERSION accepted), kIncompatible
 * (the base speaks another major version; retried every reconnect_max).
 *
 * Commands: a command that differs from the one in force is written at once; the one in force is
 * re-written cmd_period after the last WHEEL_CMD frame, periodic re-sends on a fixed grid (no drift
 * from late calls). An unchanged command does not cause a frame of its own.
 *
 * Motors: setMotorsEnabled(false) holds the command in force at stop whatever setCommand() asks and
 * tells the base (MOTORS, protocol 1.1; again after every handshake) until setMotorsEnabled(true).
 *
 * Safety: the command in force becomes stop when no setCommand() came for cmd_timeout (sent at
 * once, not at the next period); when the base is silent for link_timeout the link is lost, a stop
 * is sent and the handshake starts again (the base's own watchdog stops the motors when nothing
 * reaches it); shutdown() sends stop before closing.
 *
 * Threading: not thread-safe; the caller serialises every call (the node holds one mutex). Only
 * process() and shutdown() open or close the port, so waitInput() may run without the lock while
 * no other thread calls those two.
 */
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"
#include "yamabico_rl/base/serial_port.h"

namespace yamabico_rl {
namespace base {

/** @brief Parameters of the host side (config/base.yaml documents each). */
struct HostLinkConfig {
  std::string port = "/dev/ttyUSB0";  //!< serial device (or the emulator's symlink)
  int baud = 115200;                  //!< 8N1
  double cmd_timeout = 0.5;           //!< [s] no command for this long: stop
  double cmd_period = 0.05;           //!< [s] the command in force is re-sent this often
  double heartbeat_period = 0.5;      //!< [s] HEARTBEAT (round-trip time) period
  double link_timeout = 0.5;          //!< [s] no valid frame from the base for this long: link lost
  double hello_period = 0.2;          //!< [s] HELLO repeat while handshaking
  double handshake_timeout = 2.0;     //!< [s] no VERSION for this long after opening: reopen the port
  double reconnect_min = 0.1;         //!< [s] first reopen delay
  double reconnect_max = 2.0;         //!< [s] largest reopen delay (the backoff doubles up to it)
  double base_watchdog = 0.3;         //!< [s] motor watchdog asked of the base in HELLO (0: its default)
  double frame_timeout = 0.02;        //!< [s] a frame whose bytes stop for this long is abandoned
  double write_timeout = 0.05;        //!< [s] a write the port does not take within this fails the port

  template <class V>
  void visit(V& v) {
    v("port", port, 0, 0, "serial device (or the emulator's symlink)");
    v("baud", baud, 9600, 921600, "baud rate (8N1): 9600 19200 38400 57600 115200 230400 460800 921600");
    v("cmd_timeout", cmd_timeout, 0.01, 60.0, "[s] command watchdog: stop when no command came for this long");
    v("cmd_period", cmd_period, 0.005, 1.0, "[s] re-send period of the command in force");
    v("heartbeat_period", heartbeat_period, 0.01, 60.0, "[s] heartbeat period");
    v("link_timeout", link_timeout, 0.05, 60.0, "[s] base silent for this long: link lost");
    v("hello_period", hello_period, 0.01, 10.0, "[s] HELLO repeat while handshaking");
    v("handshake_timeout", handshake_timeout, 0.05, 60.0, "[s] no VERSION this long after opening: reopen");
    v("reconnect_min", reconnect_min, 0.01, 60.0, "[s] first reopen delay");
    v("reconnect_max", reconnect_max, 0.01, 600.0, "[s] largest reopen delay");
    v("base_watchdog", base_watchdog, 0.0, 65.0, "[s] motor watchdog asked of the base (0: its default)");
    v("frame_timeout", frame_timeout, 0.001, 1.0, "[s] inter-byte timeout of a frame");
    v("write_timeout", write_timeout, 0.001, 5.0, "[s] write timeout");
  }
  /** @brief Range checks and the checks that relate fields; throws ParamError naming the parameter. */
  void check();
};

enum class LinkState { kClosed, kHandshaking, kConnected, kIncompatible };
/** @brief "closed", "handshaking", "connected", "incompatible". */
const char* linkStateName(LinkState s);

/** @brief Counters of the host side (the decoder's are in DecoderStats). */
struct LinkStats {
  uint64_t frames_out = 0;      //!< frames written
  uint64_t bytes_out = 0;
  uint64_t commands_out = 0;    //!< WHEEL_CMD frames written
  uint64_t unknown_type = 0;    //!< valid frames of a type this driver does not know
  uint64_t bad_payload = 0;     //!< valid frames whose payload is too short or malformed
  uint64_t missed = 0;          //!< frames lost by the base's sequence numbers (dropped or damaged)
  uint64_t unexpected = 0;      //!< host-to-base types received (an echoing port?)
  uint64_t ignored = 0;         //!< data frames before the handshake completed
  uint64_t base_errors = 0;     //!< ERROR frames from the base
  uint64_t opens = 0;           //!< successful opens of the port
  uint64_t open_failures = 0;
  uint64_t link_losses = 0;     //!< connected -> not connected
  uint64_t watchdog_stops = 0;  //!< times the command watchdog replaced a command by stop
  uint64_t clamped = 0;         //!< commands clamped to the base's max_wheel_speed
  uint64_t sonar_mismatch = 0;  //!< SONAR frames dropped: their count differs from VERSION's sonar_count
  double rtt = -1.0;            //!< [s] last heartbeat round trip; -1 none yet
};

class HostLink {
 public:
  using Clock = std::chrono::steady_clock;

  /** @brief Called (inside process() or setCommand()) as things happen. Any may be empty. */
  struct Callbacks {
    std::function<void(LinkState, const std::string& reason)> on_state;
    std::function<void(const Version&)> on_version;
    std::function<void(const Odometry&, Clock::time_point received)> on_odometry;
    std::function<void(const Sonar&, Clock::time_point received)> on_sonar;
    std::function<void(const Status&)> on_status;
    std::function<void(const Error&)> on_error;
    std::function<void(const WheelCmd&, Clock::time_point written)> on_command_sent;
    /** The port could not be opened (missing device, no permission...); `failures` in a row so far. */
    std::function<void(const std::string& error, long long failures)> on_open_failed;
  };

  /** @brief Checks the config (throws ParamError); the port is opened by the first process(). */
  HostLink(const HostLinkConfig& config, Callbacks callbacks = {});
  ~HostLink();
  HostLink(const HostLink&) = delete;
  HostLink& operator=(const HostLink&) = delete;

  /** @brief A new command: in force at once (written now when connected), feeds the watchdog. */
  void setCommand(const WheelCmd& cmd, Clock::time_point now);
  /**
   * @brief Opens / reads / decodes / answers / sends what is due at @p now. Returns how long [s]
   * the caller may wait for input before calling again (at most 0.1).
   */
  double process(Clock::time_point now);
  /**
   * @brief Motors on or off. Off: the command in force is stop at once and stays stop whatever
   * setCommand() asks (the watchdog keeps counting), and the base is told (MOTORS) now and after each
   * handshake; on: the next setCommand() drives again.
   */
  void setMotorsEnabled(bool enabled, Clock::time_point now);
  bool motorsEnabled() const { return motors_enabled_; }
  /** @brief The base refused MOTORS (a protocol 1.0 base): only the host's stop commands hold the wheels. */
  bool baseLacksMotors() const { return base_lacks_motors_; }
  /** @brief Waits up to @p timeout [s] for input on the port (sleeps when it is closed). */
  void waitInput(double timeout) const;
  /** @brief Sends stop (when the port is open) and closes it. process() opens it again. */
  void shutdown();

  LinkState state() const { return state_; }
  const std::string& lastError() const { return last_error_; }
  const DecoderStats& decoderStats() const { return decoder_.stats(); }
  const LinkStats& stats() const { return stats_; }
  const HostLinkConfig& config() const { return cfg_; }
  /** @brief The base's VERSION (valid once connected). */
  const Version& version() const { return version_; }
  /** @brief The command now in force (stop after the watchdog or before any command). */
  const WheelCmd& command() const { return current_; }
  /** @brief True when the watchdog (or no command yet) holds the wheels at stop. */
  bool watchdogActive() const { return watchdog_; }
  /** @brief [s] since the last setCommand(); -1 before the first. */
  double commandAge(Clock::time_point now) const;
  bool hasStatus() const { return has_status_; }
  const Status& lastStatus() const { return status_; }

 private:
  void tryOpen(Clock::time_point now);
  void dropPort(const std::string& reason, Clock::time_point now);
  void setState(LinkState s, const std::string& reason);
  void readInput(Clock::time_point now);
  void handleFrame(const Frame& f, Clock::time_point now);
  void handleVersion(const Version& v, uint8_t seq, Clock::time_point now);
  /** @brief Writes the command in force; @p periodic: a re-send due on the cmd_period grid. */
  void sendCommand(Clock::time_point now, bool periodic = false);
  /** @brief The command that would be in force now (stop when disabled or by the watchdog), clamped. */
  WheelCmd effectiveCommand(bool* clamped = nullptr) const;
  void sendMotors();
  void sendHello(Clock::time_point now);
  void sendHeartbeat(Clock::time_point now);
  template <class M>
  void send(const M& m);
  uint32_t hostMs(Clock::time_point t) const;

  HostLinkConfig cfg_;
  Callbacks cb_;
  SerialPort port_;
  FrameDecoder decoder_;
  std::vector<Frame> frames_;
  std::vector<uint8_t> out_;
  LinkState state_ = LinkState::kClosed;
  std::string last_error_;
  long long open_failures_in_row_ = 0;
  bool port_failed_ = false;
  std::string port_failure_;
  LinkStats stats_;
  Version version_;
  Status status_;
  bool has_status_ = false;
  uint8_t tx_seq_ = 0;
  bool have_rx_seq_ = false;
  uint8_t rx_seq_ = 0;

  Clock::time_point epoch_;
  Clock::time_point next_open_, opened_at_, next_hello_, next_cmd_, next_heartbeat_;
  Clock::time_point last_rx_, last_byte_, last_cmd_time_;
  double backoff_;
  bool have_cmd_ = false;
  bool watchdog_ = true;
  WheelCmd current_;
  WheelCmd requested_;
  bool motors_enabled_ = true;
  bool base_lacks_motors_ = false;
};

}  // namespace base
}  // namespace yamabico_rl
