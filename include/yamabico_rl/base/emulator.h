#pragma once
/**
 * @file emulator.h
 * @brief The base side of the protocol (docs/PROTOCOL.md) on a pseudo-terminal, driving the core
 * simulator's robot: what the Yamabico's firmware does, so that the host driver and the whole
 * hardware bringup run and are tested without a robot. ROS-free.
 *
 * It answers HELLO with VERSION, obeys WHEEL_CMD (speeds quantised to the simulator's three wheel
 * levels) and MOTORS (disabled: the wheels stay stopped), stops on its own watchdog, streams ODOMETRY (encoder counts integrated from the
 * simulated wheel speeds), SONAR (the simulated ring) and STATUS while a session is open, answers
 * HEARTBEAT, and reports refused frames with ERROR. The world's physics runs in real time
 * (physics_dt steps on the wall clock); an episode that ends (target touched, collision, timeout)
 * is reported and, with auto_reset, the next scenario is placed (the encoders count on).
 *
 * Faults for tests: garbage bytes before frames (never 0xAA, so that a correct receiver counts each
 * of them as garbage), dropped frames, frames with a wrong CRC, frames cut short (only while a
 * session is open and faults are enabled); silence (input read and thrown away, nothing sent, so
 * the watchdog stops the motors); disconnect (close(): the pty and its symlink vanish).
 */
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"
#include "yamabico_rl/base/serial_port.h"
#include "yamabico_rl/sim/scenario.h"
#include "yamabico_rl/sim/world.h"

namespace yamabico_rl {
namespace base {

/** @brief The emulated base (config/base_emulator.yaml documents each field). */
struct EmulatorConfig {
  std::string link = "/tmp/yamabico_base";  //!< symlink made to the pty slave (the host's `port`)
  double odom_rate = 20.0;          //!< [Hz] ODOMETRY
  double sonar_rate = 10.0;         //!< [Hz] SONAR
  double status_rate = 2.0;         //!< [Hz] STATUS (also at once when a flag changes)
  double default_watchdog = 0.5;    //!< [s] motor watchdog when HELLO asks for 0
  double host_timeout = 1.0;        //!< [s] no valid frame from the host for this long: session closed
  int ticks_per_metre = 10000;      //!< encoder counts per metre of wheel travel
  double max_wheel_speed = 0.5;     //!< [m/s] faster commands are refused (ERROR BAD_VALUE, stop)
  double battery_voltage = 24.0;    //!< [V] reported in STATUS
  double frame_timeout = 0.02;      //!< [s] inter-byte timeout of the base's decoder
  std::string scenario_file;        //!< scenarios to cycle through; empty: seeded random scenarios
  bool auto_reset = true;           //!< place the next scenario when an episode ends
  bool faults_enabled = false;      //!< inject the faults below (switchable at run time)
  double garbage_prob = 0.0;        //!< [-] per frame: a burst of garbage bytes before it
  int garbage_max_bytes = 16;       //!< a burst is 1 .. this many bytes
  double drop_prob = 0.0;           //!< [-] per frame: not sent at all
  double bad_crc_prob = 0.0;        //!< [-] per frame: sent with a wrong CRC
  double truncate_prob = 0.0;       //!< [-] per frame: only its first bytes are sent

  template <class V>
  void visit(V& v) {
    v("link", link, 0, 0, "symlink to the pseudo-terminal (the driver's port)");
    v("odom_rate", odom_rate, 1.0, 255.0, "[Hz] ODOMETRY rate");
    v("sonar_rate", sonar_rate, 1.0, 255.0, "[Hz] SONAR rate");
    v("status_rate", status_rate, 1.0, 255.0, "[Hz] STATUS rate");
    v("default_watchdog", default_watchdog, 0.01, 65.0, "[s] motor watchdog when HELLO asks for 0");
    v("host_timeout", host_timeout, 0.05, 60.0, "[s] host silent this long: session closed");
    v("ticks_per_metre", ticks_per_metre, 1, 10000000, "encoder counts per metre");
    v("max_wheel_speed", max_wheel_speed, 0.01, 30.0, "[m/s] largest accepted wheel speed");
    v("battery_voltage", battery_voltage, 0.0, 65.0, "[V] reported battery voltage");
    v("frame_timeout", frame_timeout, 0.001, 1.0, "[s] inter-byte timeout");
    v("scenario_file", scenario_file, 0, 0, "scenario YAML file, empty for random");
    v("auto_reset", auto_reset, 0, 1, "place the next scenario when an episode ends");
    v("faults/enabled", faults_enabled, 0, 1, "inject the faults");
    v("faults/garbage_prob", garbage_prob, 0.0, 1.0, "[-] garbage burst before a frame");
    v("faults/garbage_max_bytes", garbage_max_bytes, 1, 1000, "largest garbage burst");
    v("faults/drop_prob", drop_prob, 0.0, 1.0, "[-] frame dropped");
    v("faults/bad_crc_prob", bad_crc_prob, 0.0, 1.0, "[-] frame with a wrong CRC");
    v("faults/truncate_prob", truncate_prob, 0.0, 1.0, "[-] frame cut short");
  }
  /** @brief Range checks and relations (drop + bad_crc + truncate <= 1); throws ParamError. */
  void check();
};

/** @brief What the emulator did, for diagnostics and for tests to compare with the host's counts. */
struct EmulatorStats {
  uint64_t frames_out = 0;              //!< frames handed to the pty whole and intact
  uint64_t bytes_out = 0;
  uint64_t overflow_bytes = 0;          //!< bytes the pty did not take (host not reading)
  uint64_t injected_garbage_bytes = 0;
  uint64_t injected_garbage_bursts = 0;
  uint64_t injected_dropped = 0;
  uint64_t injected_bad_crc = 0;
  uint64_t injected_truncated = 0;
  uint64_t hellos = 0;                  //!< sessions opened
  uint64_t session_timeouts = 0;        //!< sessions closed because the host went silent
  uint64_t commands = 0;                //!< WHEEL_CMD accepted
  uint64_t errors_sent = 0;             //!< ERROR frames
  uint64_t watchdog_stops = 0;
  uint64_t motor_switches = 0;          //!< MOTORS frames accepted
  uint64_t disconnects = 0;
  uint64_t episodes = 0;
  uint64_t successes = 0;
  uint64_t physics_steps = 0;
  uint64_t skipped_steps = 0;           //!< physics steps skipped because the process fell behind
};

class BaseEmulator {
 public:
  using Clock = std::chrono::steady_clock;

  struct Callbacks {
    /** An episode ended: the world's state is still the terminal one. */
    std::function<void(uint32_t episode, sim::Outcome, int steps, double duration, const sim::Scenario&)> on_episode_end;
    /** A scenario was placed (the first one and after each reset). */
    std::function<void(uint32_t episode, const sim::Scenario&)> on_episode_start;
    /** The applied wheel levels changed (written by a command, the watchdog, a session end). */
    std::function<void(const sim::WheelLevels&, Clock::time_point)> on_motors;
    /** A WHEEL_CMD frame arrived (before it is applied). */
    std::function<void(const WheelCmd&, Clock::time_point)> on_command;
  };

  /** @brief Checks both configs (throws ParamError) and places the first scenario. */
  BaseEmulator(const EmulatorConfig& config, const sim::SimConfig& sim_config, Callbacks callbacks = {});
  ~BaseEmulator();

  /** @brief Creates the pseudo-terminal and its symlink; throws std::runtime_error. */
  void open();
  /** @brief Disconnect: motors stop, the session ends, the pty and its symlink vanish. */
  void close();
  bool isOpen() const { return pty_.isOpen(); }
  /** @brief The pty master's descriptor (-1 when closed), to wait on. */
  int fd() const { return pty_.fd(); }
  const std::string& slavePath() const { return pty_.slavePath(); }
  const std::string& link() const { return cfg_.link; }

  /** @brief Reads, answers, steps the physics up to @p now, sends what is due; returns the wait [s] until the next deadline. */
  double process(Clock::time_point now);
  /** @brief Waits up to @p timeout [s] for input from the host. */
  void waitInput(double timeout) const;

  void setSilent(bool silent) { silent_ = silent; }
  bool silent() const { return silent_; }
  void setFaults(bool enabled) { cfg_.faults_enabled = enabled; }
  bool faultsEnabled() const { return cfg_.faults_enabled; }
  /** @brief Places @p s as a new episode (ends the running one as a reset). */
  void startScenario(const sim::Scenario& s);
  /** @brief Ends the running episode as a reset and places the next one: the scenario file's next, or
   * episode e's random scenario drawn from its own stream, as the simulator and the trainer draw it. */
  void startNextScenario();

  sim::World& world() { return *world_; }
  const EmulatorConfig& config() const { return cfg_; }
  const EmulatorStats& stats() const { return stats_; }
  const DecoderStats& decoderStats() const { return decoder_.stats(); }
  const sim::WheelLevels& levels() const { return levels_; }
  bool sessionOpen() const { return session_; }
  bool watchdogStopped() const { return watchdog_stopped_; }
  /** @brief False after MOTORS disabled them (until MOTORS enables them or a HELLO). */
  bool motorsEnabled() const { return motors_enabled_; }
  uint32_t episode() const { return episode_; }
  /** @brief The STATUS flags now. */
  uint16_t flags() const;
  /** @brief The odometry origin of the running episode (its start pose, map frame). */
  const sim::Pose2D& episodeOrigin() const { return origin_; }

 private:
  void readInput(Clock::time_point now);
  void handleFrame(const Frame& f, Clock::time_point now);
  void applyCommand(const WheelCmd& c, Clock::time_point now);
  void setLevels(const sim::WheelLevels& l, Clock::time_point now);
  void stepPhysics(Clock::time_point now);
  void endEpisode(sim::Outcome outcome);
  sim::Scenario nextScenario();
  /** @brief Resets the world to @p s as episode episode_ (the running one already ended). */
  void placeScenario(const sim::Scenario& s);
  void sendError(ErrorCode code, const Frame& f);
  void sendPeriodic(Clock::time_point now);
  template <class M>
  void send(const M& m);
  void writeBytes(const std::vector<uint8_t>& bytes);
  uint32_t baseMs(Clock::time_point t) const;

  EmulatorConfig cfg_;
  sim::SimConfig sim_cfg_;
  Callbacks cb_;
  std::unique_ptr<sim::World> world_;
  std::vector<sim::Scenario> scenarios_;
  size_t next_scenario_ = 0;
  uint32_t episode_ = 0;
  sim::Pose2D origin_;
  PseudoTerminal pty_;
  FrameDecoder decoder_;
  std::vector<Frame> frames_;
  std::vector<uint8_t> out_;
  std::mt19937_64 fault_rng_;
  EmulatorStats stats_;

  bool silent_ = false;
  bool session_ = false;
  bool watchdog_stopped_ = false;
  bool bumper_ = false;
  bool motors_enabled_ = true;
  uint8_t tx_seq_ = 0;
  uint8_t last_error_ = 0;
  uint16_t last_flags_ = 0;
  double watchdog_ = 0.5;
  sim::WheelLevels levels_;
  double enc_left_ = 0.0, enc_right_ = 0.0;  // [ticks]
  int physics_in_period_ = 0;

  Clock::time_point epoch_, last_host_frame_, last_cmd_, last_byte_;
  Clock::time_point next_physics_, next_odom_, next_sonar_, next_status_;
  std::vector<double> ranges_;
};

}  // namespace base
}  // namespace yamabico_rl
