#include "hexapod/protocol/packet_parser.hpp"

#include <algorithm>
#include <cstring>

namespace hexapod::dynamixel {

void PacketParser::compact() {
  if (begin_ == 0) return;
  const std::size_t n = end_ - begin_;
  if (n > 0) std::memmove(buf_.data(), buf_.data() + begin_, n);
  begin_ = 0;
  end_ = n;
}

void PacketParser::push(const std::uint8_t* data, std::size_t n) {
  if (n == 0 || data == nullptr) return;
  if (n > kCapacity) {  // only the newest kCapacity bytes can matter
    stats_.overflow_bytes += n - kCapacity;
    data += n - kCapacity;
    n = kCapacity;
  }
  compact();
  if (end_ + n > kCapacity) {
    const std::size_t lose = end_ + n - kCapacity;
    stats_.overflow_bytes += lose;
    begin_ = lose;
    compact();
  }
  std::memcpy(buf_.data() + end_, data, n);
  end_ += n;
}

bool PacketParser::next(Frame& out) {
  for (;;) {
    const std::size_t avail = end_ - begin_;
    const std::uint8_t* p = buf_.data() + begin_;
    if (avail == 0) return false;
    if (p[0] != 0xFF) {  // skip to the next candidate header in one go
      const auto* hit = static_cast<const std::uint8_t*>(std::memchr(p, 0xFF, avail));
      const std::size_t skip = hit == nullptr ? avail : static_cast<std::size_t>(hit - p);
      stats_.garbage_bytes += skip;
      drop(skip);
      continue;
    }
    if (avail < 2) return false;
    if (p[1] != 0xFF) {
      stats_.garbage_bytes += 1;
      drop(1);
      continue;
    }
    if (avail < 3) return false;
    if (p[2] == 0xFF) {  // FF FF FF: the first FF is noise before the header
      stats_.garbage_bytes += 1;
      drop(1);
      continue;
    }
    if (avail < kHeaderSize) return false;
    const std::uint8_t len = p[3];
    if (len < 2 || len > max_len_) {
      stats_.length_errors += 1;
      drop(1);  // rescan from the next byte: a real header may start inside
      continue;
    }
    const std::size_t total = std::size_t{len} + 4;
    if (avail < total) return false;
    if (checksum(p + 2, total - 3) != p[total - 1]) {
      stats_.checksum_errors += 1;
      drop(1);
      continue;
    }
    const std::uint8_t id = p[2];
    const std::size_t n_params = std::size_t{len} - 2;
    if (expect_id_ != kAnyId && id != expect_id_) {
      stats_.wrong_id += 1;
      drop(total);
      continue;
    }
    if (expect_params_ != kAnyLength && n_params != static_cast<std::size_t>(expect_params_)) {
      stats_.length_errors += 1;
      drop(total);
      continue;
    }
    out.id = id;
    out.code = p[4];
    out.n_params = static_cast<std::uint8_t>(n_params);
    std::copy(p + 5, p + 5 + n_params, out.params.begin());
    drop(total);
    stats_.frames += 1;
    return true;
  }
}

}  // namespace hexapod::dynamixel
