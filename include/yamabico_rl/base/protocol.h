#pragma once
/**
 * @file protocol.h
 * @brief The host <-> base RS232C protocol of docs/PROTOCOL.md: frame layout, CRC-16, and every
 * message with its encoder and checked parser. ROS-free; no I/O.
 *
 * Frame (all multi-byte fields little-endian, the CRC too):
 * @code
 *   0xAA 0x55 LEN TYPE SEQ PAYLOAD[LEN] CRC_LO CRC_HI
 * @endcode
 * LEN is the payload length (0 .. kMaxPayload); the CRC is CRC-16/CCITT-FALSE (polynomial 0x1021,
 * initial value 0xFFFF, no reflection, no final xor) over LEN, TYPE, SEQ and the payload.
 * Types below 0x80 go from the host to the base, types from 0x80 up from the base to the host.
 * A payload longer than its message's size is accepted and the extra bytes ignored (a later minor
 * version may append fields); a shorter one is refused.
 */
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace yamabico_rl {
namespace base {

constexpr uint8_t kSync1 = 0xAA;
constexpr uint8_t kSync2 = 0x55;
constexpr size_t kHeaderSize = 5;   //!< sync1, sync2, LEN, TYPE, SEQ
constexpr size_t kCrcSize = 2;
constexpr size_t kMaxPayload = 64;  //!< larger LEN values are "oversized" frames
constexpr size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;  //!< 71 bytes
constexpr uint8_t kProtocolMajor = 1;  //!< a different major version is incompatible
constexpr uint8_t kProtocolMinor = 1;  //!< minor versions only add messages and append fields
constexpr size_t kMaxSonars = (kMaxPayload - 5) / 2;  //!< 29 ranges fit in one SONAR frame

/** @brief CRC-16/CCITT-FALSE of @p n bytes, continuing from @p crc (0xFFFF to start). "123456789" -> 0x29B1. */
uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF);

/** @brief Message types. */
enum class MsgType : uint8_t {
  kHello = 0x01,         //!< host -> base: protocol version, requested watchdog
  kHeartbeat = 0x02,     //!< host -> base: ping with the host's clock
  kWheelCmd = 0x10,      //!< host -> base: wheel speeds
  kMotors = 0x11,        //!< host -> base: motors enabled or disabled (protocol 1.1)
  kVersion = 0x81,       //!< base -> host: answer to HELLO
  kHeartbeatAck = 0x82,  //!< base -> host: answer to HEARTBEAT
  kOdometry = 0x90,      //!< base -> host: encoder counts and wheel speeds
  kSonar = 0x91,         //!< base -> host: the sonar ring
  kStatus = 0xA0,        //!< base -> host: flags, battery, the base's receive counters
  kError = 0xA1,         //!< base -> host: a frame the base refused
};

/** @brief "HELLO", "WHEEL_CMD", ... or "UNKNOWN". */
const char* msgTypeName(uint8_t type);
/** @brief True for the types listed in MsgType. */
bool knownType(uint8_t type);

/** @brief One decoded frame (CRC already checked). */
struct Frame {
  uint8_t type = 0;
  uint8_t seq = 0;
  uint8_t length = 0;                         //!< payload bytes used
  std::array<uint8_t, kMaxPayload> payload{};
  uint64_t offset = 0;                        //!< decoder: position of its first byte in the stream
};

/** @brief Appends the frame for @p payload to @p out; throws std::length_error when n > kMaxPayload. */
void encodeFrame(uint8_t type, uint8_t seq, const uint8_t* payload, size_t n, std::vector<uint8_t>& out);

// ---------------------------------------------------------------------------------------------------------
// Messages. Each has kType, kSize (its payload bytes in this version), write() and read().

/** @brief Little-endian payload writer. */
class PayloadWriter {
 public:
  explicit PayloadWriter(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { u8(static_cast<uint8_t>(v)); u8(static_cast<uint8_t>(v >> 8)); }
  void u32(uint32_t v) { u16(static_cast<uint16_t>(v)); u16(static_cast<uint16_t>(v >> 16)); }
  void i16(int16_t v) { u16(static_cast<uint16_t>(v)); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }

 private:
  std::vector<uint8_t>& out_;
};

/** @brief Little-endian payload reader; reading past the end sets failed(). */
class PayloadReader {
 public:
  PayloadReader(const uint8_t* data, size_t n) : data_(data), n_(n) {}
  uint8_t u8() { return pos_ < n_ ? data_[pos_++] : (failed_ = true, 0); }
  uint16_t u16() { const uint16_t lo = u8(); return static_cast<uint16_t>(lo | (u8() << 8)); }
  uint32_t u32() { const uint32_t lo = u16(); return lo | (static_cast<uint32_t>(u16()) << 16); }
  int16_t i16() { return static_cast<int16_t>(u16()); }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  bool failed() const { return failed_; }

 private:
  const uint8_t* data_;
  size_t n_;
  size_t pos_ = 0;
  bool failed_ = false;
};

/** @brief HELLO (host -> base): starts or restarts a session. */
struct Hello {
  static constexpr MsgType kType = MsgType::kHello;
  static constexpr size_t kSize = 4;
  uint8_t major = kProtocolMajor;
  uint8_t minor = kProtocolMinor;
  uint16_t watchdog_ms = 0;  //!< [ms] motor watchdog the host asks for; 0: the base's default
  void write(PayloadWriter& w) const { w.u8(major); w.u8(minor); w.u16(watchdog_ms); }
  void read(PayloadReader& r) { major = r.u8(); minor = r.u8(); watchdog_ms = r.u16(); }
};

/** @brief HEARTBEAT (host -> base): the base answers HEARTBEAT_ACK with the same host time. */
struct Heartbeat {
  static constexpr MsgType kType = MsgType::kHeartbeat;
  static constexpr size_t kSize = 4;
  uint32_t host_time_ms = 0;  //!< [ms] host clock, wrapping
  void write(PayloadWriter& w) const { w.u32(host_time_ms); }
  void read(PayloadReader& r) { host_time_ms = r.u32(); }
};

/** @brief WHEEL_CMD (host -> base): wheel surface speeds, positive forward. */
struct WheelCmd {
  static constexpr MsgType kType = MsgType::kWheelCmd;
  static constexpr size_t kSize = 4;
  int16_t left_mm_s = 0;   //!< [mm/s]
  int16_t right_mm_s = 0;  //!< [mm/s]
  bool operator==(const WheelCmd& o) const { return left_mm_s == o.left_mm_s && right_mm_s == o.right_mm_s; }
  bool operator!=(const WheelCmd& o) const { return !(*this == o); }
  void write(PayloadWriter& w) const { w.i16(left_mm_s); w.i16(right_mm_s); }
  void read(PayloadReader& r) { left_mm_s = r.i16(); right_mm_s = r.i16(); }
};

/**
 * @brief MOTORS (host -> base, protocol 1.1): a person switched the motors off (enabled = 0) or on
 * again. Disabled, the base stops both wheels at once and applies no WHEEL_CMD until enabled; HELLO
 * enables them. A 1.0 base answers ERROR UNKNOWN_TYPE (the host's stop commands then hold the wheels).
 */
struct Motors {
  static constexpr MsgType kType = MsgType::kMotors;
  static constexpr size_t kSize = 1;
  uint8_t enabled = 1;  //!< 1 enabled, 0 disabled; other values are refused (ERROR BAD_VALUE)
  void write(PayloadWriter& w) const { w.u8(enabled); }
  void read(PayloadReader& r) { enabled = r.u8(); }
};

/** @brief VERSION (base -> host): answer to HELLO; the base's identity and fixed properties. */
struct Version {
  static constexpr MsgType kType = MsgType::kVersion;
  static constexpr size_t kSize = 18;
  uint8_t major = kProtocolMajor;
  uint8_t minor = kProtocolMinor;
  uint8_t fw_major = 0, fw_minor = 0, fw_patch = 0;  //!< firmware version
  uint8_t sonar_count = 12;
  uint16_t watchdog_ms = 0;           //!< [ms] the motor watchdog now in force
  uint32_t ticks_per_metre = 0;       //!< encoder counts per metre of wheel travel
  uint16_t max_wheel_speed_mm_s = 0;  //!< [mm/s] larger commands are refused (ERROR BAD_VALUE)
  uint8_t odom_rate_hz = 0, sonar_rate_hz = 0, status_rate_hz = 0;  //!< [Hz] periodic frames
  uint8_t reserved = 0;
  void write(PayloadWriter& w) const {
    w.u8(major); w.u8(minor); w.u8(fw_major); w.u8(fw_minor); w.u8(fw_patch); w.u8(sonar_count);
    w.u16(watchdog_ms); w.u32(ticks_per_metre); w.u16(max_wheel_speed_mm_s);
    w.u8(odom_rate_hz); w.u8(sonar_rate_hz); w.u8(status_rate_hz); w.u8(reserved);
  }
  void read(PayloadReader& r) {
    major = r.u8(); minor = r.u8(); fw_major = r.u8(); fw_minor = r.u8(); fw_patch = r.u8(); sonar_count = r.u8();
    watchdog_ms = r.u16(); ticks_per_metre = r.u32(); max_wheel_speed_mm_s = r.u16();
    odom_rate_hz = r.u8(); sonar_rate_hz = r.u8(); status_rate_hz = r.u8(); reserved = r.u8();
  }
};

/** @brief HEARTBEAT_ACK (base -> host). */
struct HeartbeatAck {
  static constexpr MsgType kType = MsgType::kHeartbeatAck;
  static constexpr size_t kSize = 8;
  uint32_t host_time_ms = 0;  //!< [ms] echoed from the HEARTBEAT
  uint32_t base_time_ms = 0;  //!< [ms] base clock (since power-up, wrapping)
  void write(PayloadWriter& w) const { w.u32(host_time_ms); w.u32(base_time_ms); }
  void read(PayloadReader& r) { host_time_ms = r.u32(); base_time_ms = r.u32(); }
};

/** @brief ODOMETRY (base -> host): cumulative encoder counts (wrapping int32) and measured speeds. */
struct Odometry {
  static constexpr MsgType kType = MsgType::kOdometry;
  static constexpr size_t kSize = 16;
  uint32_t base_time_ms = 0;  //!< [ms] when the encoders were read
  int32_t left_ticks = 0;     //!< cumulative, forward positive, wraps
  int32_t right_ticks = 0;
  int16_t left_mm_s = 0;      //!< [mm/s] measured wheel speed
  int16_t right_mm_s = 0;
  void write(PayloadWriter& w) const {
    w.u32(base_time_ms); w.i32(left_ticks); w.i32(right_ticks); w.i16(left_mm_s); w.i16(right_mm_s);
  }
  void read(PayloadReader& r) {
    base_time_ms = r.u32(); left_ticks = r.i32(); right_ticks = r.i32(); left_mm_s = r.i16(); right_mm_s = r.i16();
  }
};

/** @brief SONAR (base -> host): one reading of the whole ring, sonar 0 first. */
struct Sonar {
  static constexpr MsgType kType = MsgType::kSonar;
  static constexpr size_t kSize = 5;  //!< without the ranges: the payload is 5 + 2 * count bytes
  static constexpr uint16_t kNoEcho = 0xFFFF;  //!< nothing within range
  static constexpr uint16_t kFault = 0xFFFE;   //!< no valid reading (sensor fault)
  uint32_t base_time_ms = 0;
  uint8_t count = 0;                         //!< 1 .. kMaxSonars
  std::array<uint16_t, kMaxSonars> range_mm{};  //!< [mm] from the transducer; kNoEcho, kFault
  void write(PayloadWriter& w) const {
    w.u32(base_time_ms); w.u8(count);
    for (size_t i = 0; i < count && i < kMaxSonars; ++i) w.u16(range_mm[i]);
  }
  void read(PayloadReader& r) {
    base_time_ms = r.u32(); count = r.u8();
    for (size_t i = 0; i < count && i < kMaxSonars; ++i) range_mm[i] = r.u16();
  }
};

/** @brief STATUS (base -> host): flags, battery and the base's own receive counters. */
struct Status {
  static constexpr MsgType kType = MsgType::kStatus;
  static constexpr size_t kSize = 29;
  // flags
  static constexpr uint16_t kMotorsOn = 1 << 0;     //!< a non-zero speed is applied
  static constexpr uint16_t kWatchdog = 1 << 1;     //!< motors stopped by the base's watchdog
  static constexpr uint16_t kEstop = 1 << 2;        //!< emergency stop pressed: commands ignored
  static constexpr uint16_t kSonarFault = 1 << 3;   //!< a transducer gives no reading
  static constexpr uint16_t kMotorFault = 1 << 4;   //!< motor driver fault (over-current, ...)
  static constexpr uint16_t kBatteryLow = 1 << 5;
  static constexpr uint16_t kHostSession = 1 << 6;  //!< a HELLO was accepted; the session is open
  static constexpr uint16_t kBumper = 1 << 7;       //!< the body touches something
  static constexpr uint16_t kMotorsDisabled = 1 << 8;  //!< MOTORS disabled them: WHEEL_CMD not applied (1.1)
  uint32_t base_time_ms = 0;
  uint16_t flags = 0;
  uint16_t battery_mv = 0;       //!< [mV]
  uint32_t rx_frames = 0;        //!< valid frames the base received (wrapping counters)
  uint32_t rx_bad_crc = 0;
  uint32_t rx_truncated = 0;
  uint32_t rx_oversized = 0;
  uint32_t rx_garbage_bytes = 0;
  uint8_t last_error = 0;        //!< ErrorCode of the last ERROR sent, 0 none
  void write(PayloadWriter& w) const {
    w.u32(base_time_ms); w.u16(flags); w.u16(battery_mv); w.u32(rx_frames); w.u32(rx_bad_crc);
    w.u32(rx_truncated); w.u32(rx_oversized); w.u32(rx_garbage_bytes); w.u8(last_error);
  }
  void read(PayloadReader& r) {
    base_time_ms = r.u32(); flags = r.u16(); battery_mv = r.u16(); rx_frames = r.u32(); rx_bad_crc = r.u32();
    rx_truncated = r.u32(); rx_oversized = r.u32(); rx_garbage_bytes = r.u32(); last_error = r.u8();
  }
};

/** @brief Why the base refused a frame. */
enum class ErrorCode : uint8_t {
  kNone = 0,
  kUnknownType = 1,   //!< TYPE not known to the base
  kBadLength = 2,     //!< payload shorter than the message needs
  kBadValue = 3,      //!< a field out of range (speed above max_wheel_speed)
  kNotReady = 4,      //!< WHEEL_CMD or HEARTBEAT before a HELLO
  kVersion = 5,       //!< HELLO with an unsupported major version
};
const char* errorCodeName(uint8_t code);

/** @brief ERROR (base -> host): the base refused a frame whose CRC was right. */
struct Error {
  static constexpr MsgType kType = MsgType::kError;
  static constexpr size_t kSize = 3;
  uint8_t code = 0;  //!< ErrorCode
  uint8_t type = 0;  //!< TYPE of the refused frame
  uint8_t seq = 0;   //!< SEQ of the refused frame
  void write(PayloadWriter& w) const { w.u8(code); w.u8(type); w.u8(seq); }
  void read(PayloadReader& r) { code = r.u8(); type = r.u8(); seq = r.u8(); }
};

/** @brief Appends the frame of message @p m with sequence number @p seq to @p out. */
template <class M>
void encode(const M& m, uint8_t seq, std::vector<uint8_t>& out) {
  std::vector<uint8_t> payload;
  payload.reserve(kMaxPayload);
  PayloadWriter w(payload);
  m.write(w);
  encodeFrame(static_cast<uint8_t>(M::kType), seq, payload.data(), payload.size(), out);
}

/** @brief Result of parsing a frame as a given message. */
enum class ParseResult { kOk, kWrongType, kTooShort, kBadValue };

/** @brief Payload bytes message @p m needs (Sonar: depends on its count). */
template <class M>
size_t requiredSize(const M&) { return M::kSize; }
inline size_t requiredSize(const Sonar& s) { return Sonar::kSize + 2 * static_cast<size_t>(s.count); }

/**
 * @brief Parses @p f as message M. kTooShort when the payload is shorter than the message;
 * kBadValue for a SONAR count of 0 or above kMaxSonars.
 */
template <class M>
ParseResult parse(const Frame& f, M& m) {
  if (f.type != static_cast<uint8_t>(M::kType)) return ParseResult::kWrongType;
  if (f.length < M::kSize) return ParseResult::kTooShort;
  PayloadReader r(f.payload.data(), f.length);
  m.read(r);
  if (r.failed() || f.length < requiredSize(m)) return ParseResult::kTooShort;
  return ParseResult::kOk;
}
template <>
inline ParseResult parse<Sonar>(const Frame& f, Sonar& m) {
  if (f.type != static_cast<uint8_t>(Sonar::kType)) return ParseResult::kWrongType;
  if (f.length < Sonar::kSize) return ParseResult::kTooShort;
  const uint8_t count = f.payload[4];
  if (count == 0 || count > kMaxSonars) return ParseResult::kBadValue;
  if (f.length < Sonar::kSize + 2u * count) return ParseResult::kTooShort;
  PayloadReader r(f.payload.data(), f.length);
  m.read(r);
  return r.failed() ? ParseResult::kTooShort : ParseResult::kOk;
}

/** @brief Hex dump "AA 55 04 ..." of @p n bytes (documentation, logs, tests). */
std::string hex(const uint8_t* data, size_t n);
inline std::string hex(const std::vector<uint8_t>& v) { return hex(v.data(), v.size()); }

}  // namespace base
}  // namespace yamabico_rl
