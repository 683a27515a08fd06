// JY-901 (WIT protocol) IMU: 11-byte frames 55 TYPE d0..d7 SUM, four little-endian int16 and
// SUM = low byte of the sum of the first ten bytes. Scales from the datasheet:
//   55 51 acceleration   a = v / 32768 * 16 g        (v[3]: temperature / 100 deg C)
//   55 52 angular rate   w = v / 32768 * 2000 deg/s
//   55 53 angles         roll, pitch, yaw = v / 32768 * 180 deg (Z-Y-X Euler angles)
//   55 59 quaternion     q0..q3 = v / 32768 (w, x, y, z)
// The Arduino relay of the robot forwards the same frames. Configuration commands are
// FF AA REG LO HI (unlock FF AA 69 88 B5 on newer firmware, save FF AA 00 00 00).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hexapod/core/units.hpp"

namespace hexapod::wit {

inline constexpr std::size_t kFrameSize = 11;
inline constexpr std::uint8_t kHeader = 0x55;
inline constexpr double kGravity = 9.80665;  // m/s^2 per g

enum class FrameType : std::uint8_t {
  kTime = 0x50,
  kAcceleration = 0x51,
  kAngularVelocity = 0x52,
  kAngle = 0x53,
  kMagnetic = 0x54,
  kQuaternion = 0x59,
};

struct WitFrame {
  std::uint8_t type = 0;
  std::array<std::int16_t, 4> v{};
};

struct WitStats {
  std::uint64_t frames = 0;           // checked frames of any known type
  std::uint64_t checksum_errors = 0;
  std::uint64_t garbage_bytes = 0;    // bytes skipped while looking for 55 5x
  std::uint64_t overflow_bytes = 0;
};

// 55 followed by 0x50..0x5A starts a frame (the types the JY-901 can send).
inline constexpr bool is_frame_type(std::uint8_t t) { return t >= 0x50 && t <= 0x5A; }
std::uint8_t frame_sum(const std::uint8_t* first_ten);
// Encodes a frame (for the emulator and tests).
std::array<std::uint8_t, kFrameSize> encode(FrameType type, const std::array<std::int16_t, 4>& v);

// Streaming parser; bad checksums are counted and rescanned from the next byte. No heap.
class WitParser {
 public:
  static constexpr std::size_t kCapacity = 512;
  void push(const std::uint8_t* data, std::size_t n);
  bool next(WitFrame& out);
  const WitStats& stats() const { return stats_; }

 private:
  std::array<std::uint8_t, kCapacity> buf_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  WitStats stats_;
};


// Scales (exposed for tests and the emulator).
inline constexpr double kAccelScale = 16.0 * kGravity / 32768.0;             // m/s^2 per count
inline constexpr double kGyroScale = 2000.0 / 32768.0 * kDegToRad;  // rad/s
inline constexpr double kAngleScale = 180.0 / 32768.0 * kDegToRad;  // rad
inline constexpr double kQuatScale = 1.0 / 32768.0;

// Configuration commands (5 bytes each).
namespace cmd {
inline constexpr std::uint8_t kSave = 0x00;
inline constexpr std::uint8_t kRsw = 0x02;    // output content bits
inline constexpr std::uint8_t kRrate = 0x03;  // output rate code
inline constexpr std::uint8_t kBaud = 0x04;
inline constexpr std::uint16_t kContentAcc = 1u << 1;
inline constexpr std::uint16_t kContentGyro = 1u << 2;
inline constexpr std::uint16_t kContentAngle = 1u << 3;
inline constexpr std::uint16_t kContentQuaternion = 1u << 9;
}  // namespace cmd
using Command = std::array<std::uint8_t, 5>;
Command write_register(std::uint8_t reg, std::uint16_t value);
Command unlock();
Command save();
// Rate code for RRATE: 0.1, 0.5, 1, 2, 5, 10, 20, 50, 100, 125, 200 Hz; returns false otherwise.
bool rate_code(double hz, std::uint16_t& code);
double rate_from_code(std::uint16_t code);  // 0 when unknown

}  // namespace hexapod::wit
