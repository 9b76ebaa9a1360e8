#include "yamabico_rl/base/frame_decoder.h"

#include <cstring>

namespace yamabico_rl {
namespace base {

void FrameDecoder::feed(const uint8_t* data, size_t n, std::vector<Frame>& out) {
  if (n == 0) return;
  stats_.bytes += n;
  buf_.insert(buf_.end(), data, data + n);
  process(false, out);
}

void FrameDecoder::finish(std::vector<Frame>& out) { process(true, out); }

void FrameDecoder::clear() {
  buf_.clear();
  head_ = 0;
  damaged_left_ = 0;
  crc_pending_ = false;
}

void FrameDecoder::skip() {
  ++head_;
  if (damaged_left_ > 0) {
    ++stats_.damaged_bytes;
    if (--damaged_left_ == 0 && crc_pending_) {
      // The region ended without a valid frame inside it: the CRC really was wrong.
      ++stats_.bad_crc;
      crc_pending_ = false;
    }
  } else {
    ++stats_.garbage_bytes;
  }
}

void FrameDecoder::accept(size_t total, std::vector<Frame>& out) {
  const uint8_t* p = buf_.data() + head_;
  if (damaged_left_ > 0) {
    // A valid frame begins inside the damaged region: the damaged candidate was cut short.
    if (crc_pending_) ++stats_.truncated;
    crc_pending_ = false;
    damaged_left_ = 0;
  }
  Frame f;
  f.length = p[2];
  f.type = p[3];
  f.seq = p[4];
  f.offset = stats_.bytes - (buf_.size() - head_);
  std::memcpy(f.payload.data(), p + kHeaderSize, f.length);
  out.push_back(f);
  ++stats_.frames;
  stats_.frame_bytes += total;
  head_ += total;
}

void FrameDecoder::process(bool at_end, std::vector<Frame>& out) {
  while (head_ < buf_.size()) {
    const size_t avail = buf_.size() - head_;
    const uint8_t* p = buf_.data() + head_;
    if (p[0] != kSync1 || (avail >= 2 && p[1] != kSync2)) {
      skip();
      continue;
    }
    size_t total = kMaxFrameSize;  // unknown until LEN arrives
    if (avail >= 3) {
      const size_t len = p[2];
      if (len > kMaxPayload) {
        if (damaged_left_ == 0) {
          ++stats_.oversized;
          damaged_left_ = 3;  // sync, sync, LEN; what follows is searched again
        }
        skip();
        continue;
      }
      total = kHeaderSize + len + kCrcSize;
    }
    if (avail < total) {
      if (!at_end) break;  // wait for the rest
      if (damaged_left_ == 0) {
        ++stats_.truncated;
        damaged_left_ = avail;
      }
      skip();
      continue;
    }
    const size_t len = p[2];
    const uint16_t crc = crc16(p + 2, 3 + len);
    const uint16_t got = static_cast<uint16_t>(p[kHeaderSize + len] | (p[kHeaderSize + len + 1] << 8));
    if (crc == got) {
      accept(total, out);
      continue;
    }
    if (damaged_left_ == 0) {
      crc_pending_ = true;
      damaged_left_ = total;
    }
    skip();
  }
  // What is left is less than one frame: move it to the front.
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
  head_ = 0;
}

}  // namespace base
}  // namespace yamabico_rl
