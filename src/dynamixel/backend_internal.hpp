// What the backend's files share: the per-servo record and the result ordering. Private to
// hexapod_dynamixel.
#pragma once

#include <chrono>
#include <cstdint>

#include "hexapod/dynamixel/backend.hpp"

namespace hexapod::dynamixel {

// The servo's units (hexapod_servo), as the backend's files use them.
using servo::ConvertStatus;
using servo::kCentrePosition;
using servo::PositionUnits;

inline double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Keeps the more serious result: closed > fault > bus error > timeout > ok.
inline int severity(hw::HwResult r) {
  switch (r) {
    case hw::HwResult::kOk: return 0;
    case hw::HwResult::kTimeout: return 1;
    case hw::HwResult::kBusError: return 2;
    case hw::HwResult::kFault: return 3;
    case hw::HwResult::kClosed: return 4;
  }
  return 4;
}
inline void worsen(hw::HwResult& worst, hw::HwResult r) {
  if (severity(r) > severity(worst)) worst = r;
}

inline constexpr int kWriteTimeoutMs = 50;
inline constexpr std::uint8_t kFaultBits = static_cast<std::uint8_t>(ErrorBit::kOverheating) |
                                           static_cast<std::uint8_t>(ErrorBit::kOverload);

struct DynamixelBackend::Servo {
  const JointSpec* joint = nullptr;
  std::uint8_t id = 0;
  bool present = false;          // answered the start-up ping
  int failures = 0;              // consecutive cycles without a position
  bool dead = false;             // only probed every probe_every cycles
  bool have_position = false;
  std::uint16_t position = kCentrePosition;
  std::uint16_t speed = 0;
  std::uint16_t load = 0;
  std::uint8_t voltage = 0;      // 0.1 V
  std::uint8_t temperature = 0;  // deg C
  bool have_status = false;
  std::uint8_t error = 0;        // error byte of the last status packet
  std::uint8_t error_seen = 0;   // every bit seen since start
  std::uint64_t timeouts = 0;
  std::uint64_t bus_errors = 0;  // corrupt replies attributed to this servo's transactions
  std::uint64_t limit_clamps = 0;   // goals clamped to the joint limits
  std::uint64_t range_clamps = 0;   // goals clamped to 0..1023
  std::uint16_t goal = kCentrePosition;
  bool torque = false;           // Torque Enable as read at start or last written
};

}  // namespace hexapod::dynamixel
