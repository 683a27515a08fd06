#include "hexapod/protocol/wit.hpp"

#include <cmath>
#include <cstring>

namespace hexapod::wit {

std::uint8_t frame_sum(const std::uint8_t* first_ten) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < 10; ++i) sum += first_ten[i];
  return static_cast<std::uint8_t>(sum & 0xFFu);
}

std::array<std::uint8_t, kFrameSize> encode(FrameType type, const std::array<std::int16_t, 4>& v) {
  std::array<std::uint8_t, kFrameSize> f{};
  f[0] = kHeader;
  f[1] = static_cast<std::uint8_t>(type);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto u = static_cast<std::uint16_t>(v[i]);
    f[2 + 2 * i] = static_cast<std::uint8_t>(u & 0xFF);
    f[3 + 2 * i] = static_cast<std::uint8_t>(u >> 8);
  }
  f[10] = frame_sum(f.data());
  return f;
}

void WitParser::push(const std::uint8_t* data, std::size_t n) {
  if (n == 0 || data == nullptr) return;
  if (n > kCapacity) {
    stats_.overflow_bytes += n - kCapacity;
    data += n - kCapacity;
    n = kCapacity;
  }
  const std::size_t held = end_ - begin_;
  if (held + n > kCapacity) {  // keep the newest bytes
    const std::size_t lose = held + n - kCapacity;
    stats_.overflow_bytes += lose;
    begin_ += lose;
  }
  if (begin_ > 0) {
    std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  std::memcpy(buf_.data() + end_, data, n);
  end_ += n;
}

bool WitParser::next(WitFrame& out) {
  for (;;) {
    const std::size_t avail = end_ - begin_;
    const std::uint8_t* p = buf_.data() + begin_;
    if (avail == 0) return false;
    if (p[0] != kHeader) {
      const auto* hit = static_cast<const std::uint8_t*>(std::memchr(p, kHeader, avail));
      const std::size_t skip = hit == nullptr ? avail : static_cast<std::size_t>(hit - p);
      stats_.garbage_bytes += skip;
      begin_ += skip;
      continue;
    }
    if (avail < 2) return false;
    if (!is_frame_type(p[1])) {
      stats_.garbage_bytes += 1;
      begin_ += 1;
      continue;
    }
    if (avail < kFrameSize) return false;
    if (frame_sum(p) != p[10]) {
      stats_.checksum_errors += 1;
      begin_ += 1;  // a real header may start inside the rejected bytes
      continue;
    }
    out.type = p[1];
    for (std::size_t i = 0; i < 4; ++i) {
      out.v[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(p[2 + 2 * i] | (p[3 + 2 * i] << 8)));
    }
    begin_ += kFrameSize;
    stats_.frames += 1;
    return true;
  }
}

Command write_register(std::uint8_t reg, std::uint16_t value) {
  return {0xFF, 0xAA, reg, static_cast<std::uint8_t>(value & 0xFF), static_cast<std::uint8_t>(value >> 8)};
}
Command unlock() { return {0xFF, 0xAA, 0x69, 0x88, 0xB5}; }
Command save() { return write_register(cmd::kSave, 0); }

namespace {
constexpr std::array<double, 11> kRates{0.1, 0.5, 1, 2, 5, 10, 20, 50, 100, 125, 200};
}

bool rate_code(double hz, std::uint16_t& code) {
  for (std::size_t i = 0; i < kRates.size(); ++i) {
    if (std::fabs(kRates[i] - hz) < 1e-9) {
      code = static_cast<std::uint16_t>(i + 1);
      return true;
    }
  }
  return false;
}

double rate_from_code(std::uint16_t code) {
  return code >= 1 && code <= kRates.size() ? kRates[code - 1] : 0.0;
}

}  // namespace hexapod::wit
