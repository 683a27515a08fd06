// Fuzzes the JY-901 WIT parser and the IMU tracker: whatever arrives, the sample stays finite
// and unit-norm where it must.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hexapod/dynamixel/imu_tracker.hpp"
#include "hexapod/protocol/wit.hpp"

namespace {
void check(bool ok) {
  if (!ok) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t chunk = 1 + data[0] % 32;
  data += 1;
  size -= 1;
  hexapod::wit::WitParser parser;
  hexapod::wit::ImuTracker imu(0.2);
  hexapod::wit::WitFrame f;
  double t = 0.0;
  for (std::size_t i = 0; i < size; i += chunk) {
    const std::size_t n = size - i < chunk ? size - i : chunk;
    parser.push(data + i, n);
    while (parser.next(f)) {
      check(hexapod::wit::is_frame_type(f.type));
      imu.apply(f, t);
    }
    t += 0.001;
    const auto& s = imu.sample(t);
    double norm = 0.0;
    for (double c : s.orientation) {
      check(std::isfinite(c));
      norm += c * c;
    }
    check(std::fabs(norm - 1.0) < 1e-6);
    check(std::isfinite(s.gamma) && std::isfinite(s.beta) && std::isfinite(s.phi));
    check(std::fabs(s.gamma) <= 3.1416 && std::fabs(s.beta) <= 3.1416 && std::fabs(s.phi) <= 3.1416);
  }
  const auto& st = parser.stats();
  check(st.frames * hexapod::wit::kFrameSize <= size);  // frames never overlap
  return 0;
}
