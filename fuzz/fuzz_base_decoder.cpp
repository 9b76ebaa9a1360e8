// libFuzzer target of the base frame decoder (include/yamabico_rl/base/frame_decoder.h).
//
// Build and run: ./yamabico fuzz base_decoder [--seconds N] (fuzz/README.md); the normal build replays its
// committed corpus as a test (fuzz/replay.cpp).
//
// Besides memory safety (ASan, UBSan), each input checks the decoder's promises:
//  1. every byte is accounted for: bytes == frame_bytes + garbage + damaged + buffered, and after
//     finish() nothing is buffered;
//  2. the result does not depend on the chunking (whole input, byte by byte, chunks the input chooses);
//  3. every decoded frame re-encodes to the bytes it came from and parses as any message without harm;
//  4. a valid frame placed anywhere in the input is decoded, unless another valid frame decoded from
//     the input covers its first byte.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "yamabico_rl/base/frame_decoder.h"
#include "yamabico_rl/base/protocol.h"

using namespace yamabico_rl::base;

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_base_decoder: violated: %s\n", what);
    std::abort();
  }
}

struct Result {
  std::vector<Frame> frames;
  DecoderStats stats;
};

template <class Chunker>
Result decode(const uint8_t* data, size_t n, Chunker next_chunk) {
  FrameDecoder d;
  Result r;
  size_t i = 0;
  while (i < n) {
    const size_t k = std::min(n - i, next_chunk());
    d.feed(data + i, k, r.frames);
    const DecoderStats& s = d.stats();
    check(s.bytes == s.frame_bytes + s.garbage_bytes + s.damaged_bytes + d.buffered(), "byte accounting (feed)");
    check(d.buffered() < kMaxFrameSize, "buffer bounded by one frame");
    i += k;
  }
  d.finish(r.frames);
  const DecoderStats& s = d.stats();
  check(d.buffered() == 0, "finish() consumes everything");
  check(s.bytes == n, "bytes counted");
  check(s.bytes == s.frame_bytes + s.garbage_bytes + s.damaged_bytes, "byte accounting (finish)");
  check(s.frames == r.frames.size(), "frame count");
  r.stats = s;
  return r;
}

bool sameFrames(const Result& a, const Result& b) {
  if (a.frames.size() != b.frames.size()) return false;
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const Frame& x = a.frames[i];
    const Frame& y = b.frames[i];
    if (x.type != y.type || x.seq != y.seq || x.length != y.length || x.offset != y.offset ||
        std::memcmp(x.payload.data(), y.payload.data(), x.length) != 0) {
      return false;
    }
  }
  return a.stats.garbage_bytes == b.stats.garbage_bytes && a.stats.bad_crc == b.stats.bad_crc &&
         a.stats.truncated == b.stats.truncated && a.stats.oversized == b.stats.oversized &&
         a.stats.damaged_bytes == b.stats.damaged_bytes;
}

template <class M>
void parseAs(const Frame& f) {
  M m;
  (void)parse(f, m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // 1 + 2: whole, byte by byte, and chunk sizes drawn from the input itself.
  const Result whole = decode(data, size, [] { return static_cast<size_t>(-1); });
  const Result bytewise = decode(data, size, [] { return size_t(1); });
  check(sameFrames(whole, bytewise), "byte-by-byte feeding gives the same result");
  size_t pos = 0;
  const Result chunked = decode(data, size, [&] { return size_t(1) + (size ? data[pos++ % size] % 97 : 0); });
  check(sameFrames(whole, chunked), "chunked feeding gives the same result");

  // 3: each frame re-encodes to its own bytes; parsing as anything is safe.
  for (const Frame& f : whole.frames) {
    std::vector<uint8_t> again;
    encodeFrame(f.type, f.seq, f.payload.data(), f.length, again);
    check(f.offset + again.size() <= size, "frame inside the input");
    check(std::memcmp(again.data(), data + f.offset, again.size()) == 0, "frame re-encodes to its bytes");
    parseAs<Hello>(f); parseAs<Heartbeat>(f); parseAs<WheelCmd>(f); parseAs<Version>(f);
    parseAs<HeartbeatAck>(f); parseAs<Odometry>(f); parseAs<Sonar>(f); parseAs<Status>(f); parseAs<Error>(f);
  }

  // 4: a valid frame inserted at a position the input chooses is found.
  if (size >= 2) {
    const size_t at = (static_cast<size_t>(data[0]) << 8 | data[1]) % (size + 1);
    std::vector<uint8_t> stream(data, data + at);
    WheelCmd c;
    c.left_mm_s = 123;
    c.right_mm_s = -456;
    std::vector<uint8_t> marker;
    encode(c, 0x5A, marker);
    stream.insert(stream.end(), marker.begin(), marker.end());
    stream.insert(stream.end(), data + at, data + size);
    const Result r = decode(stream.data(), stream.size(), [] { return static_cast<size_t>(-1); });
    bool found = false, covered = false;
    for (const Frame& f : r.frames) {
      const uint64_t end = f.offset + kHeaderSize + f.length + kCrcSize;
      if (f.offset == at && f.type == marker[3] && f.seq == 0x5A) found = true;
      if (f.offset < at && end > at) covered = true;
    }
    check(found || covered, "a valid frame anywhere in the stream is decoded");
  }
  return 0;
}
