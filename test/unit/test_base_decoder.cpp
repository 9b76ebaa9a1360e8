// The incremental frame decoder: clean streams, each kind of damage (garbage, partial frames, bad
// CRCs, oversized lengths) recovered from and counted per kind, byte accounting, chunking invariance.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"

using namespace yamabico_rl::base;

namespace {

std::vector<uint8_t> odomFrame(uint8_t seq, int32_t ticks = 1234) {
  Odometry o;
  o.base_time_ms = 1000u + seq;
  o.left_ticks = ticks;
  o.right_ticks = -ticks;
  o.left_mm_s = 200;
  o.right_mm_s = -200;
  std::vector<uint8_t> out;
  encode(o, seq, out);
  return out;
}

std::vector<uint8_t> sonarFrame(uint8_t seq) {
  Sonar s;
  s.count = 12;
  for (int i = 0; i < 12; ++i) s.range_mm[i] = static_cast<uint16_t>(300 + 100 * i);
  s.range_mm[3] = 0x55AA;  // sync-like bytes inside the payload
  s.range_mm[4] = 0xAA55;
  std::vector<uint8_t> out;
  encode(s, seq, out);
  return out;
}

void append(std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

struct Decoded {
  std::vector<Frame> frames;
  DecoderStats stats;
};

Decoded decodeAll(const std::vector<uint8_t>& bytes, bool finish = true) {
  FrameDecoder d;
  Decoded r;
  d.feed(bytes.data(), bytes.size(), r.frames);
  if (finish) d.finish(r.frames);
  r.stats = d.stats();
  EXPECT_EQ(d.stats().bytes, d.stats().frame_bytes + d.stats().garbage_bytes + d.stats().damaged_bytes + d.buffered());
  return r;
}

std::vector<uint8_t> seqs(const Decoded& r) {
  std::vector<uint8_t> s;
  for (const Frame& f : r.frames) s.push_back(f.seq);
  return s;
}

}  // namespace

TEST(BaseDecoder, CleanStream) {
  std::vector<uint8_t> s;
  for (uint8_t i = 0; i < 20; ++i) append(s, i % 2 ? sonarFrame(i) : odomFrame(i));
  const Decoded r = decodeAll(s);
  ASSERT_EQ(r.frames.size(), 20u);
  for (uint8_t i = 0; i < 20; ++i) EXPECT_EQ(r.frames[i].seq, i);
  EXPECT_EQ(r.stats.errors(), 0u);
  EXPECT_EQ(r.stats.garbage_bytes, 0u);
  Sonar sn;
  ASSERT_EQ(parse(r.frames[1], sn), ParseResult::kOk);
  EXPECT_EQ(sn.range_mm[3], 0x55AA);
  EXPECT_EQ(sn.range_mm[4], 0xAA55);
}

TEST(BaseDecoder, EmptyPayloadFrame) {
  std::vector<uint8_t> s;
  encodeFrame(0x90, 3, nullptr, 0, s);
  const Decoded r = decodeAll(s);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].length, 0);
  Odometry o;
  EXPECT_EQ(parse(r.frames[0], o), ParseResult::kTooShort);
}

TEST(BaseDecoder, GarbageIsSkippedAndCountedByTheByte) {
  std::vector<uint8_t> s = {0x00, 0x13, 0x55, 0xFF, 0x7E};  // 5 bytes, no sync byte
  append(s, odomFrame(1));
  for (int i = 0; i < 7; ++i) s.push_back(static_cast<uint8_t>(i * 37 + 1));  // 7 more
  append(s, odomFrame(2));
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{1, 2}));
  EXPECT_EQ(r.stats.garbage_bytes, 12u);
  EXPECT_EQ(r.stats.errors(), 0u);
}

TEST(BaseDecoder, GarbageWithSyncBytesStillFindsTheFrames) {
  // Lone sync bytes, a sync pair followed by a plausible length, a false start right before a frame.
  std::vector<uint8_t> s = {0xAA, 0x01, 0xAA, 0xAA, 0x55, 0x03, 0x10, 0x00, 0xAA};
  append(s, odomFrame(5));
  s.push_back(0xAA);
  s.push_back(0x55);
  append(s, odomFrame(6));
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{5, 6}));
}

TEST(BaseDecoder, PartialFrameFollowedByAFrameIsTruncated) {
  const std::vector<uint8_t> full = odomFrame(1);
  std::vector<uint8_t> s(full.begin(), full.begin() + 9);  // header + a few payload bytes
  append(s, odomFrame(2));
  append(s, odomFrame(3));
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{2, 3}));
  EXPECT_EQ(r.stats.truncated, 1u);
  EXPECT_EQ(r.stats.bad_crc, 0u);
  EXPECT_EQ(r.stats.garbage_bytes, 0u);
  EXPECT_EQ(r.stats.damaged_bytes, 9u);
}

TEST(BaseDecoder, EveryCutOfAFrameIsRecoveredFrom) {
  const std::vector<uint8_t> full = sonarFrame(1);
  for (size_t cut = 1; cut < full.size(); ++cut) {
    std::vector<uint8_t> s(full.begin(), full.begin() + cut);
    append(s, odomFrame(2));
    const Decoded r = decodeAll(s);
    EXPECT_EQ(seqs(r), (std::vector<uint8_t>{2})) << "cut after " << cut << " bytes";
    if (cut == 1) {
      EXPECT_EQ(r.stats.garbage_bytes, 1u);  // a lone sync byte is no frame start
      EXPECT_EQ(r.stats.errors(), 0u);
    } else {
      EXPECT_EQ(r.stats.errors(), 1u) << "cut after " << cut;
    }
  }
}

TEST(BaseDecoder, PartialFrameAtTheEndWaitsThenFinishCountsIt) {
  std::vector<uint8_t> s = odomFrame(1);
  const std::vector<uint8_t> second = odomFrame(2);
  s.insert(s.end(), second.begin(), second.begin() + 6);
  FrameDecoder d;
  std::vector<Frame> out;
  d.feed(s.data(), s.size(), out);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(d.buffered(), 6u);
  EXPECT_EQ(d.stats().truncated, 0u);
  d.finish(out);  // inter-byte timeout
  EXPECT_EQ(d.stats().truncated, 1u);
  EXPECT_EQ(d.buffered(), 0u);
  // ... and the decoder is ready for the next frame.
  d.feed(second.data(), second.size(), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].seq, 2);
}

TEST(BaseDecoder, BadCrcIsCountedOnceAndTheNextFrameDecoded) {
  std::vector<uint8_t> bad = sonarFrame(1);  // its payload holds AA 55 pairs: a false start inside
  bad[bad.size() - 1] ^= 0x40;
  std::vector<uint8_t> s = odomFrame(0);
  append(s, bad);
  append(s, odomFrame(2));
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{0, 2}));
  EXPECT_EQ(r.stats.bad_crc, 1u);
  EXPECT_EQ(r.stats.truncated, 0u);
  EXPECT_EQ(r.stats.garbage_bytes, 0u);
  EXPECT_EQ(r.stats.damaged_bytes, bad.size());
}

TEST(BaseDecoder, CorruptedPayloadByteIsABadCrc) {
  for (size_t i = 2; i < 21; ++i) {  // LEN, TYPE, SEQ, payload, CRC of an ODOMETRY frame
    std::vector<uint8_t> bad = odomFrame(1);
    if (i == 2) continue;  // a changed LEN moves the frame's end: covered below
    bad[i] ^= 0x01;
    std::vector<uint8_t> s = bad;
    append(s, odomFrame(2));
    const Decoded r = decodeAll(s);
    EXPECT_EQ(seqs(r), (std::vector<uint8_t>{2})) << "byte " << i;
    EXPECT_EQ(r.stats.bad_crc, 1u) << "byte " << i;
  }
}

TEST(BaseDecoder, CorruptedLengthIsRecoveredFrom) {
  for (int len = 0; len < 256; ++len) {
    std::vector<uint8_t> bad = odomFrame(1);
    if (bad[2] == len) continue;
    bad[2] = static_cast<uint8_t>(len);
    std::vector<uint8_t> s = bad;
    append(s, odomFrame(2));
    append(s, odomFrame(3));
    const Decoded r = decodeAll(s);
    EXPECT_EQ(seqs(r), (std::vector<uint8_t>{2, 3})) << "LEN " << len;
    EXPECT_EQ(r.stats.errors(), 1u) << "LEN " << len;
    if (len > static_cast<int>(kMaxPayload)) {
      EXPECT_EQ(r.stats.oversized, 1u) << "LEN " << len;
    }
  }
}

TEST(BaseDecoder, OversizedLength) {
  std::vector<uint8_t> s = {0xAA, 0x55, 0xC8, 0x90, 0x01};  // LEN 200 > 64
  append(s, odomFrame(7));
  s.push_back(0xAA);
  s.push_back(0x55);
  s.push_back(0xFF);
  append(s, odomFrame(8));
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{7, 8}));
  EXPECT_EQ(r.stats.oversized, 2u);
  EXPECT_EQ(r.stats.garbage_bytes, 2u);  // TYPE and SEQ of the first oversized header
  EXPECT_EQ(r.stats.bad_crc + r.stats.truncated, 0u);
}

TEST(BaseDecoder, OversizedLengthThatIsASyncByte) {
  std::vector<uint8_t> s = {0xAA, 0x55, 0xAA};  // LEN 0xAA: also the start of the next frame?
  const std::vector<uint8_t> f = odomFrame(9);
  append(s, std::vector<uint8_t>(f.begin() + 1, f.end()));  // the LEN byte doubles as its sync
  const Decoded r = decodeAll(s);
  EXPECT_EQ(seqs(r), (std::vector<uint8_t>{9}));
  EXPECT_EQ(r.stats.oversized, 1u);
}

TEST(BaseDecoder, ResultDoesNotDependOnChunking) {
  std::mt19937 rng(7);
  std::vector<uint8_t> s;
  for (uint8_t i = 0; i < 60; ++i) {
    std::vector<uint8_t> f = i % 3 ? odomFrame(i, static_cast<int32_t>(rng())) : sonarFrame(i);
    switch (rng() % 6) {
      case 0: f[f.size() - 2] ^= 0x11; break;            // bad CRC
      case 1: f.resize(1 + rng() % (f.size() - 1)); break;  // cut short
      case 2: for (int k = 0; k < 5; ++k) s.push_back(static_cast<uint8_t>(rng())); break;  // garbage
      default: break;
    }
    append(s, f);
  }
  const Decoded whole = decodeAll(s);
  for (int trial = 0; trial < 20; ++trial) {
    FrameDecoder d;
    std::vector<Frame> out;
    size_t i = 0;
    while (i < s.size()) {
      const size_t n = trial == 0 ? 1 : std::min<size_t>(s.size() - i, 1 + rng() % 40);
      d.feed(s.data() + i, n, out);
      i += n;
    }
    d.finish(out);
    ASSERT_EQ(out.size(), whole.frames.size());
    for (size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k].seq, whole.frames[k].seq);
    EXPECT_EQ(d.stats().bad_crc, whole.stats.bad_crc);
    EXPECT_EQ(d.stats().truncated, whole.stats.truncated);
    EXPECT_EQ(d.stats().oversized, whole.stats.oversized);
    EXPECT_EQ(d.stats().garbage_bytes, whole.stats.garbage_bytes);
  }
}

TEST(BaseDecoder, RandomFaultsLoseOnlyTheDamagedFrames) {
  // Every intact frame is decoded, whatever damage surrounds it; counts match the injection.
  std::mt19937 rng(11);
  std::vector<uint8_t> s, expected;
  int bad_crc = 0, cut = 0;
  size_t garbage = 0;
  for (int i = 0; i < 2000; ++i) {
    const uint8_t seq = static_cast<uint8_t>(i);
    std::vector<uint8_t> f = i % 2 ? odomFrame(seq, static_cast<int32_t>(rng())) : sonarFrame(seq);
    const unsigned r = rng() % 10;
    if (r == 0) {
      f[f.size() - 1 - rng() % 2] ^= static_cast<uint8_t>(1 + rng() % 255);
      ++bad_crc;
    } else if (r == 1) {
      f.resize(1 + rng() % (f.size() - 1));
      ++cut;
    } else {
      expected.push_back(seq);
    }
    if (rng() % 4 == 0) {
      const int n = 1 + static_cast<int>(rng() % 10);
      for (int k = 0; k < n; ++k) {
        const uint8_t b = static_cast<uint8_t>(rng() % 255);
        s.push_back(b >= 0xAA ? b + 1 : b);  // never a sync byte: counted exactly as garbage
      }
      garbage += static_cast<size_t>(n);
    }
    append(s, f);
  }
  const Decoded run = decodeAll(s);
  EXPECT_EQ(seqs(run), expected);
  // A damaged frame is counted once; one that begins inside another damaged one is part of it.
  const uint64_t counted = run.stats.errors();  // a frame cut after AA 55 may read as oversized
  EXPECT_LE(counted, static_cast<uint64_t>(bad_crc + cut));
  EXPECT_GE(counted, static_cast<uint64_t>(0.8 * (bad_crc + cut)));
  EXPECT_GT(run.stats.truncated, 0u);
  EXPECT_GT(run.stats.bad_crc, 0u);
  // Garbage: the injected bytes, give or take those next to damaged frames (a damaged frame that
  // begins inside another damaged one is part of it up to that one's end; its tail reads as garbage).
  EXPECT_NEAR(static_cast<double>(run.stats.garbage_bytes), static_cast<double>(garbage), 0.1 * garbage);
}

// docs/PROTOCOL.md section 5: bytes searched again inside a damaged candidate's extent belong to that
// candidate (damaged), never to garbage; only bytes outside every candidate are garbage. So a bad CRC
// adds nothing to rx_garbage_bytes, a frame cut short counts its bytes up to the next frame as
// damaged, and an oversized header is 3 damaged bytes with what follows searched as usual.
TEST(BaseDecoder, BytesSearchedAgainInsideADamagedCandidateAreNotGarbage) {
  std::vector<uint8_t> bad = odomFrame(1);
  bad[bad.size() - 1] ^= 0x40;
  std::vector<uint8_t> s = bad;
  append(s, odomFrame(2));
  Decoded r = decodeAll(s);
  EXPECT_EQ(r.stats.bad_crc, 1u);
  EXPECT_EQ(r.stats.garbage_bytes, 0u);
  EXPECT_EQ(r.stats.damaged_bytes, bad.size());

  const std::vector<uint8_t> whole = odomFrame(3);
  s.assign(whole.begin(), whole.begin() + 9);  // cut after 9 bytes, the next frame follows at once
  append(s, odomFrame(4));
  r = decodeAll(s);
  EXPECT_EQ(r.stats.truncated, 1u);
  EXPECT_EQ(r.stats.garbage_bytes, 0u);
  EXPECT_EQ(r.stats.damaged_bytes, 9u);
  EXPECT_EQ(seqs(r), std::vector<uint8_t>({4}));

  s = {0xAA, 0x55, 200, 0x13, 0x7E};  // oversized: its 3 header bytes; then 2 garbage bytes
  append(s, odomFrame(5));
  r = decodeAll(s);
  EXPECT_EQ(r.stats.oversized, 1u);
  EXPECT_EQ(r.stats.damaged_bytes, 3u);
  EXPECT_EQ(r.stats.garbage_bytes, 2u);
  EXPECT_EQ(seqs(r), std::vector<uint8_t>({5}));
}
