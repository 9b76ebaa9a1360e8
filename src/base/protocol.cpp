#include "yamabico_rl/base/protocol.h"

#include <cstdio>
#include <stdexcept>

namespace yamabico_rl {
namespace base {
namespace {

// Table of the MSB-first CRC-16 with polynomial 0x1021, built once.
struct CrcTable {
  uint16_t t[256];
  CrcTable() {
    for (int i = 0; i < 256; ++i) {
      uint16_t c = static_cast<uint16_t>(i << 8);
      for (int b = 0; b < 8; ++b) c = static_cast<uint16_t>((c & 0x8000) ? (c << 1) ^ 0x1021 : c << 1);
      t[i] = c;
    }
  }
};
const CrcTable kCrcTable;

}  // namespace

uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) crc = static_cast<uint16_t>((crc << 8) ^ kCrcTable.t[((crc >> 8) ^ data[i]) & 0xFF]);
  return crc;
}

const char* msgTypeName(uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::kHello: return "HELLO";
    case MsgType::kHeartbeat: return "HEARTBEAT";
    case MsgType::kWheelCmd: return "WHEEL_CMD";
    case MsgType::kMotors: return "MOTORS";
    case MsgType::kVersion: return "VERSION";
    case MsgType::kHeartbeatAck: return "HEARTBEAT_ACK";
    case MsgType::kOdometry: return "ODOMETRY";
    case MsgType::kSonar: return "SONAR";
    case MsgType::kStatus: return "STATUS";
    case MsgType::kError: return "ERROR";
  }
  return "UNKNOWN";
}

bool knownType(uint8_t type) { return std::string(msgTypeName(type)) != "UNKNOWN"; }

const char* errorCodeName(uint8_t code) {
  switch (static_cast<ErrorCode>(code)) {
    case ErrorCode::kNone: return "NONE";
    case ErrorCode::kUnknownType: return "UNKNOWN_TYPE";
    case ErrorCode::kBadLength: return "BAD_LENGTH";
    case ErrorCode::kBadValue: return "BAD_VALUE";
    case ErrorCode::kNotReady: return "NOT_READY";
    case ErrorCode::kVersion: return "VERSION";
  }
  return "UNKNOWN";
}

void encodeFrame(uint8_t type, uint8_t seq, const uint8_t* payload, size_t n, std::vector<uint8_t>& out) {
  if (n > kMaxPayload) {
    throw std::length_error("frame payload of " + std::to_string(n) + " bytes exceeds " + std::to_string(kMaxPayload));
  }
  const size_t start = out.size();
  out.push_back(kSync1);
  out.push_back(kSync2);
  out.push_back(static_cast<uint8_t>(n));
  out.push_back(type);
  out.push_back(seq);
  out.insert(out.end(), payload, payload + n);
  const uint16_t crc = crc16(out.data() + start + 2, 3 + n);
  out.push_back(static_cast<uint8_t>(crc & 0xFF));
  out.push_back(static_cast<uint8_t>(crc >> 8));
}

std::string hex(const uint8_t* data, size_t n) {
  std::string s;
  s.reserve(n * 3);
  char b[4];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02X", data[i]);
    if (i) s += ' ';
    s += b;
  }
  return s;
}

}  // namespace base
}  // namespace yamabico_rl
