// The protocol of docs/PROTOCOL.md: CRC-16/CCITT-FALSE, encode/decode round trips of every message,
// payload checks, and the document's byte-level examples (read from the document itself).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"

using namespace yamabico_rl::base;

namespace {

/** Decodes one whole frame; fails the test unless the bytes are exactly one valid frame. */
Frame decodeOne(const std::vector<uint8_t>& bytes) {
  FrameDecoder d;
  std::vector<Frame> out;
  d.feed(bytes.data(), bytes.size(), out);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(d.stats().errors(), 0u);
  EXPECT_EQ(d.stats().garbage_bytes, 0u);
  return out.empty() ? Frame() : out[0];
}

template <class M>
M roundTrip(const M& m, uint8_t seq) {
  std::vector<uint8_t> bytes;
  encode(m, seq, bytes);
  EXPECT_EQ(bytes.size(), kHeaderSize + requiredSize(m) + kCrcSize);
  const Frame f = decodeOne(bytes);
  EXPECT_EQ(f.type, static_cast<uint8_t>(M::kType));
  EXPECT_EQ(f.seq, seq);
  M back;
  EXPECT_EQ(parse(f, back), ParseResult::kOk);
  return back;
}

/** The examples of docs/PROTOCOL.md, section "Examples": each message and the frame it gives. */
struct Example {
  std::string name;
  std::function<void(std::vector<uint8_t>&)> make;
};

std::vector<Example> examples() {
  return {
      {"HELLO", [](std::vector<uint8_t>& o) { Hello h; h.watchdog_ms = 300; encode(h, 0, o); }},
      {"VERSION", [](std::vector<uint8_t>& o) {
         Version v;
         v.fw_major = 1; v.sonar_count = 12; v.watchdog_ms = 300; v.ticks_per_metre = 10000;
         v.max_wheel_speed_mm_s = 500; v.odom_rate_hz = 20; v.sonar_rate_hz = 10; v.status_rate_hz = 2;
         encode(v, 0, o);
       }},
      {"WHEEL_CMD", [](std::vector<uint8_t>& o) { WheelCmd c; c.left_mm_s = 200; c.right_mm_s = -200; encode(c, 1, o); }},
      {"WHEEL_CMD stop", [](std::vector<uint8_t>& o) { encode(WheelCmd(), 2, o); }},
      {"HEARTBEAT", [](std::vector<uint8_t>& o) { Heartbeat h; h.host_time_ms = 1500; encode(h, 3, o); }},
      {"HEARTBEAT_ACK", [](std::vector<uint8_t>& o) {
         HeartbeatAck a; a.host_time_ms = 1500; a.base_time_ms = 987654; encode(a, 4, o);
       }},
      {"ODOMETRY", [](std::vector<uint8_t>& o) {
         Odometry m; m.base_time_ms = 987700; m.left_ticks = 12345; m.right_ticks = -2;
         m.left_mm_s = 200; m.right_mm_s = -200; encode(m, 5, o);
       }},
      {"SONAR", [](std::vector<uint8_t>& o) {
         Sonar s; s.base_time_ms = 987750; s.count = 12;
         const uint16_t r[12] = {350, 1200, 2480, Sonar::kNoEcho, 800, 150, 95, Sonar::kNoEcho, Sonar::kNoEcho,
                                 Sonar::kFault, 2000, 640};
         for (int i = 0; i < 12; ++i) s.range_mm[i] = r[i];
         encode(s, 6, o);
       }},
      {"STATUS", [](std::vector<uint8_t>& o) {
         Status s; s.base_time_ms = 988000; s.flags = Status::kMotorsOn | Status::kHostSession;
         s.battery_mv = 24000; s.rx_frames = 42; s.rx_bad_crc = 1; encode(s, 7, o);
       }},
      {"ERROR", [](std::vector<uint8_t>& o) {
         Error e; e.code = static_cast<uint8_t>(ErrorCode::kBadValue); e.type = 0x10; e.seq = 9; encode(e, 8, o);
       }},
      {"MOTORS off", [](std::vector<uint8_t>& o) { Motors m; m.enabled = 0; encode(m, 10, o); }},
  };
}

std::string readDoc() {
  std::ifstream in(std::string(YAMABICO_SOURCE_DIR) + "/docs/PROTOCOL.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<uint8_t> parseHex(const std::string& s) {
  std::vector<uint8_t> v;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) v.push_back(static_cast<uint8_t>(std::stoi(tok, nullptr, 16)));
  return v;
}

}  // namespace

TEST(BaseProtocol, CrcCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
  // Incremental computation gives the same result.
  const auto* p = reinterpret_cast<const uint8_t*>(s.data());
  EXPECT_EQ(crc16(p + 4, 5, crc16(p, 4)), 0x29B1);
}

TEST(BaseProtocol, FrameLayout) {
  std::vector<uint8_t> out;
  const uint8_t payload[3] = {1, 2, 3};
  encodeFrame(0x42, 0x17, payload, 3, out);
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[0], 0xAA);
  EXPECT_EQ(out[1], 0x55);
  EXPECT_EQ(out[2], 3);
  EXPECT_EQ(out[3], 0x42);
  EXPECT_EQ(out[4], 0x17);
  const uint16_t crc = crc16(out.data() + 2, 6);
  EXPECT_EQ(out[8], crc & 0xFF);  // little-endian
  EXPECT_EQ(out[9], crc >> 8);
  std::vector<uint8_t> big(kMaxPayload + 1);
  EXPECT_THROW(encodeFrame(0x42, 0, big.data(), big.size(), out), std::length_error);
}

TEST(BaseProtocol, RoundTripEveryMessage) {
  Hello h;
  h.major = 1; h.minor = 3; h.watchdog_ms = 65535;
  const Hello h2 = roundTrip(h, 0);
  EXPECT_EQ(h2.major, 1); EXPECT_EQ(h2.minor, 3); EXPECT_EQ(h2.watchdog_ms, 65535);

  Heartbeat hb;
  hb.host_time_ms = 0xDEADBEEF;
  EXPECT_EQ(roundTrip(hb, 255).host_time_ms, 0xDEADBEEFu);

  WheelCmd c;
  c.left_mm_s = -32768; c.right_mm_s = 32767;
  EXPECT_EQ(roundTrip(c, 1), c);

  Version v;
  v.major = 1; v.minor = 2; v.fw_major = 3; v.fw_minor = 4; v.fw_patch = 5; v.sonar_count = 12;
  v.watchdog_ms = 300; v.ticks_per_metre = 4000000000u; v.max_wheel_speed_mm_s = 500;
  v.odom_rate_hz = 20; v.sonar_rate_hz = 10; v.status_rate_hz = 2;
  const Version v2 = roundTrip(v, 2);
  EXPECT_EQ(v2.minor, 2); EXPECT_EQ(v2.fw_major, 3); EXPECT_EQ(v2.fw_minor, 4); EXPECT_EQ(v2.fw_patch, 5);
  EXPECT_EQ(v2.sonar_count, 12); EXPECT_EQ(v2.watchdog_ms, 300); EXPECT_EQ(v2.ticks_per_metre, 4000000000u);
  EXPECT_EQ(v2.max_wheel_speed_mm_s, 500); EXPECT_EQ(v2.odom_rate_hz, 20); EXPECT_EQ(v2.sonar_rate_hz, 10);
  EXPECT_EQ(v2.status_rate_hz, 2);

  HeartbeatAck a;
  a.host_time_ms = 7; a.base_time_ms = 0xFFFFFFFF;
  const HeartbeatAck a2 = roundTrip(a, 3);
  EXPECT_EQ(a2.host_time_ms, 7u); EXPECT_EQ(a2.base_time_ms, 0xFFFFFFFFu);

  Odometry o;
  o.base_time_ms = 123456; o.left_ticks = INT32_MIN; o.right_ticks = INT32_MAX; o.left_mm_s = -5; o.right_mm_s = 5;
  const Odometry o2 = roundTrip(o, 4);
  EXPECT_EQ(o2.base_time_ms, 123456u); EXPECT_EQ(o2.left_ticks, INT32_MIN); EXPECT_EQ(o2.right_ticks, INT32_MAX);
  EXPECT_EQ(o2.left_mm_s, -5); EXPECT_EQ(o2.right_mm_s, 5);

  for (uint8_t count : {uint8_t(1), uint8_t(12), static_cast<uint8_t>(kMaxSonars)}) {
    Sonar s;
    s.base_time_ms = 99; s.count = count;
    for (size_t i = 0; i < count; ++i) s.range_mm[i] = static_cast<uint16_t>(i * 1000 + 7);
    const Sonar s2 = roundTrip(s, 5);
    EXPECT_EQ(s2.count, count);
    for (size_t i = 0; i < count; ++i) EXPECT_EQ(s2.range_mm[i], s.range_mm[i]);
  }

  Status st;
  st.base_time_ms = 1; st.flags = 0xFFFF; st.battery_mv = 24100; st.rx_frames = 1u << 31; st.rx_bad_crc = 2;
  st.rx_truncated = 3; st.rx_oversized = 4; st.rx_garbage_bytes = 5; st.last_error = 3;
  const Status st2 = roundTrip(st, 6);
  EXPECT_EQ(st2.flags, 0xFFFF); EXPECT_EQ(st2.battery_mv, 24100); EXPECT_EQ(st2.rx_frames, 1u << 31);
  EXPECT_EQ(st2.rx_bad_crc, 2u); EXPECT_EQ(st2.rx_truncated, 3u); EXPECT_EQ(st2.rx_oversized, 4u);
  EXPECT_EQ(st2.rx_garbage_bytes, 5u); EXPECT_EQ(st2.last_error, 3);

  Error e;
  e.code = 4; e.type = 0x10; e.seq = 200;
  const Error e2 = roundTrip(e, 7);
  EXPECT_EQ(e2.code, 4); EXPECT_EQ(e2.type, 0x10); EXPECT_EQ(e2.seq, 200);
}

TEST(BaseProtocol, ShortPayloadsAreRefusedLongerOnesAccepted) {
  std::vector<uint8_t> bytes;
  const uint8_t three[3] = {1, 2, 3};
  encodeFrame(static_cast<uint8_t>(MsgType::kWheelCmd), 0, three, 3, bytes);
  WheelCmd c;
  EXPECT_EQ(parse(decodeOne(bytes), c), ParseResult::kTooShort);

  bytes.clear();
  const uint8_t six[6] = {0x10, 0x00, 0x20, 0x00, 0xEE, 0xEE};  // a later minor version's extra field
  encodeFrame(static_cast<uint8_t>(MsgType::kWheelCmd), 0, six, 6, bytes);
  ASSERT_EQ(parse(decodeOne(bytes), c), ParseResult::kOk);
  EXPECT_EQ(c.left_mm_s, 16);
  EXPECT_EQ(c.right_mm_s, 32);

  Odometry o;
  EXPECT_EQ(parse(decodeOne(bytes), o), ParseResult::kWrongType);

  // SONAR: count 0 or above the maximum is a bad value; ranges missing for the count is too short.
  Sonar s;
  for (uint8_t count : {uint8_t(0), static_cast<uint8_t>(kMaxSonars + 1)}) {
    std::vector<uint8_t> p = {0, 0, 0, 0, count, 1, 2};
    bytes.clear();
    encodeFrame(static_cast<uint8_t>(MsgType::kSonar), 0, p.data(), p.size(), bytes);
    EXPECT_EQ(parse(decodeOne(bytes), s), ParseResult::kBadValue);
  }
  std::vector<uint8_t> p = {0, 0, 0, 0, 12, 1, 2, 3, 4};
  bytes.clear();
  encodeFrame(static_cast<uint8_t>(MsgType::kSonar), 0, p.data(), p.size(), bytes);
  EXPECT_EQ(parse(decodeOne(bytes), s), ParseResult::kTooShort);
}

TEST(BaseProtocol, TypeNames) {
  EXPECT_STREQ(msgTypeName(0x10), "WHEEL_CMD");
  EXPECT_STREQ(msgTypeName(0x91), "SONAR");
  EXPECT_STREQ(msgTypeName(0x33), "UNKNOWN");
  EXPECT_TRUE(knownType(0xA1));
  EXPECT_FALSE(knownType(0x00));
  EXPECT_STREQ(errorCodeName(4), "NOT_READY");
}

TEST(BaseProtocol, DocumentExamplesAreTheseMessagesAndCheck) {
  const std::string doc = readDoc();
  ASSERT_FALSE(doc.empty()) << "docs/PROTOCOL.md not found under " << YAMABICO_SOURCE_DIR;
  // Every frame written out in the document decodes as exactly one valid frame.
  const std::regex frame_line(R"((^|\n)\s*(AA 55( [0-9A-F]{2})+)\s*(?=\n))");
  int found = 0;
  for (std::sregex_iterator it(doc.begin(), doc.end(), frame_line), end; it != end; ++it) {
    const std::vector<uint8_t> bytes = parseHex((*it)[2].str());
    SCOPED_TRACE((*it)[2].str());
    const Frame f = decodeOne(bytes);
    // And its CRC is the one computed by hand from the bytes.
    const uint16_t crc = crc16(bytes.data() + 2, bytes.size() - 4);
    EXPECT_EQ(bytes[bytes.size() - 2], crc & 0xFF);
    EXPECT_EQ(bytes[bytes.size() - 1], crc >> 8);
    EXPECT_TRUE(knownType(f.type));
    ++found;
  }
  EXPECT_GE(found, static_cast<int>(examples().size()));
  // Each message of the examples table is in the document, byte for byte.
  for (const Example& e : examples()) {
    std::vector<uint8_t> b;
    e.make(b);
    EXPECT_NE(doc.find(hex(b)), std::string::npos) << e.name << " example missing from docs/PROTOCOL.md: " << hex(b);
  }
}
