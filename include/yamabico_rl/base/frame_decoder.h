#pragma once
/**
 * @file frame_decoder.h
 * @brief Incremental decoder of the frames of protocol.h: bytes in any chunking, valid frames out,
 * resynchronisation after every kind of damage, each counted.
 *
 * The decoder looks for 0xAA 0x55 at the head of its buffer. A candidate whose LEN exceeds
 * kMaxPayload is "oversized"; a complete candidate whose CRC fails is held as a damaged region of
 * its declared extent, and the search restarts one byte after its first byte, so that a valid
 * frame that begins inside a damaged one (the damaged one was cut short) is still found. The
 * damaged region is then counted once: "truncated" when a valid frame began inside it, else
 * "bad_crc". Failures that begin inside an open damaged region are part of it and not counted
 * again (the region keeps its extent: bytes of such a failure beyond it are searched as usual and
 * may count as garbage). finish() ends the stream (or an inter-byte timeout): a buffered incomplete candidate is
 * "truncated", and the bytes after it are searched as usual. Bytes skipped outside any candidate
 * are "garbage".
 *
 * Every byte is accounted for exactly once:
 *   bytes == frame_bytes + garbage_bytes + damaged_bytes + buffered().
 * The result does not depend on how the input is split into feed() calls.
 */
#include <cstddef>
#include <cstdint>
#include <vector>

#include "yamabico_rl/base/protocol.h"

namespace yamabico_rl {
namespace base {

/** @brief What the decoder saw, by kind. */
struct DecoderStats {
  uint64_t bytes = 0;          //!< bytes fed
  uint64_t frames = 0;         //!< valid frames
  uint64_t frame_bytes = 0;    //!< bytes of valid frames
  uint64_t garbage_bytes = 0;  //!< bytes outside any frame candidate
  uint64_t bad_crc = 0;        //!< complete candidates with a wrong CRC
  uint64_t truncated = 0;      //!< candidates cut short (a valid frame began inside, or the stream ended)
  uint64_t oversized = 0;      //!< candidates with LEN > kMaxPayload
  uint64_t damaged_bytes = 0;  //!< bytes of bad_crc, truncated and oversized candidates
  /** @brief Damaged candidates of every kind. */
  uint64_t errors() const { return bad_crc + truncated + oversized; }
};

class FrameDecoder {
 public:
  /** @brief Appends @p n bytes and appends every frame they complete to @p out, in stream order. */
  void feed(const uint8_t* data, size_t n, std::vector<Frame>& out);
  /** @brief Ends the stream (or a frame timed out): resolves every buffered byte, frames to @p out. */
  void finish(std::vector<Frame>& out);
  /** @brief Drops the buffer without counting (the port was reopened); counters are kept. */
  void clear();
  /** @brief Bytes held, waiting for the rest of a candidate. */
  size_t buffered() const { return buf_.size() - head_; }
  const DecoderStats& stats() const { return stats_; }
  void resetStats() { stats_ = DecoderStats(); }

 private:
  void process(bool at_end, std::vector<Frame>& out);
  void skip();
  void accept(size_t total, std::vector<Frame>& out);

  std::vector<uint8_t> buf_;
  size_t head_ = 0;
  size_t damaged_left_ = 0;   // bytes from head_ to the end of the open damaged region
  bool crc_pending_ = false;  // the open region is a CRC failure not yet classified
  DecoderStats stats_;
};

}  // namespace base
}  // namespace yamabico_rl
