// Dynamixel Protocol 1.0 codec (pure: no I/O, no heap). Packets on the wire are
//   FF FF ID LEN INSTR|ERROR PARAM... CHECKSUM,  LEN = number of params + 2,
//   CHECKSUM = ~(ID + LEN + INSTR + PARAMs) & 0xFF.
// An instruction packet carries an instruction; the servo's status packet carries its error byte.
// Control table addresses are those of the RX-28 / RX-64 (Robotis e-manual).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hexapod::dynamixel {

inline constexpr std::uint8_t kBroadcastId = 0xFE;
inline constexpr std::uint8_t kMaxId = 0xFD;
inline constexpr std::size_t kHeaderSize = 4;       // FF FF ID LEN
inline constexpr std::size_t kMaxPacketSize = 4 + 255;

enum class Instruction : std::uint8_t {
  kPing = 0x01,
  kReadData = 0x02,
  kWriteData = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kReset = 0x06,
  kSyncWrite = 0x83,
};
const char* to_string(Instruction i);

// RX-28 / RX-64 control table (EEPROM below 24, RAM from 24).
namespace reg {
inline constexpr std::uint8_t kModelNumber = 0;        // 2 bytes
inline constexpr std::uint8_t kId = 3;
inline constexpr std::uint8_t kBaudRate = 4;
inline constexpr std::uint8_t kReturnDelayTime = 5;    // 2 us per unit, factory 250
inline constexpr std::uint8_t kCwAngleLimit = 6;       // 2 bytes
inline constexpr std::uint8_t kCcwAngleLimit = 8;      // 2 bytes
inline constexpr std::uint8_t kHighestTemperature = 11;
inline constexpr std::uint8_t kLowestVoltage = 12;     // 0.1 V
inline constexpr std::uint8_t kHighestVoltage = 13;
inline constexpr std::uint8_t kMaxTorque = 14;         // 2 bytes
inline constexpr std::uint8_t kStatusReturnLevel = 16;
inline constexpr std::uint8_t kAlarmLed = 17;
inline constexpr std::uint8_t kAlarmShutdown = 18;     // error bits that turn torque off
inline constexpr std::uint8_t kTorqueEnable = 24;
inline constexpr std::uint8_t kLed = 25;
inline constexpr std::uint8_t kCwComplianceMargin = 26;   // position units (hexapod/servo/position_loop.hpp)
inline constexpr std::uint8_t kCcwComplianceMargin = 27;
inline constexpr std::uint8_t kCwComplianceSlope = 28;    // 7 steps, 2..128
inline constexpr std::uint8_t kCcwComplianceSlope = 29;
inline constexpr std::uint8_t kGoalPosition = 30;      // 2 bytes, 0..1023
inline constexpr std::uint8_t kMovingSpeed = 32;       // 2 bytes, 0 = maximum
inline constexpr std::uint8_t kTorqueLimit = 34;       // 2 bytes, 0..1023
inline constexpr std::uint8_t kPresentPosition = 36;   // 2 bytes
inline constexpr std::uint8_t kPresentSpeed = 38;      // 2 bytes, bit 10 = CW
inline constexpr std::uint8_t kPresentLoad = 40;       // 2 bytes, bit 10 = CW
inline constexpr std::uint8_t kPresentVoltage = 42;    // 0.1 V
inline constexpr std::uint8_t kPresentTemperature = 43;  // deg C
inline constexpr std::uint8_t kRegistered = 44;
inline constexpr std::uint8_t kMoving = 46;
inline constexpr std::uint8_t kLock = 47;
inline constexpr std::uint8_t kPunch = 48;             // 2 bytes
inline constexpr std::size_t kTableSize = 50;
}  // namespace reg

// Bits of the status packet's error byte.
enum class ErrorBit : std::uint8_t {
  kInputVoltage = 0x01,
  kAngleLimit = 0x02,
  kOverheating = 0x04,
  kRange = 0x08,
  kChecksum = 0x10,
  kOverload = 0x20,
  kInstruction = 0x40,
};
inline constexpr std::array<ErrorBit, 7> kAllErrorBits{
    ErrorBit::kInputVoltage, ErrorBit::kAngleLimit, ErrorBit::kOverheating, ErrorBit::kRange,
    ErrorBit::kChecksum,     ErrorBit::kOverload,   ErrorBit::kInstruction};
const char* to_string(ErrorBit b);
inline constexpr bool has(std::uint8_t error, ErrorBit b) {
  return (error & static_cast<std::uint8_t>(b)) != 0;
}
// "none", or the set bits by name joined with '|', e.g. "overheating|overload"; bit 7 is "bit7".
std::string error_names(std::uint8_t error);

// A packet being built; no heap. size == 0 means the builder refused its arguments.
struct Packet {
  std::array<std::uint8_t, kMaxPacketSize> bytes{};
  std::size_t size = 0;
  const std::uint8_t* data() const { return bytes.data(); }
};

// Checksum over ID, LEN, instruction/error and params (n bytes starting at the ID).
std::uint8_t checksum(const std::uint8_t* from_id, std::size_t n);

// Generic packet: code is the instruction (or, in a status packet, the error byte).
bool build_packet(std::uint8_t id, std::uint8_t code, const std::uint8_t* params,
                  std::size_t n_params, Packet& out);
bool build_ping(std::uint8_t id, Packet& out);
bool build_read(std::uint8_t id, std::uint8_t address, std::uint8_t length, Packet& out);
bool build_write(std::uint8_t id, std::uint8_t address, const std::uint8_t* data,
                 std::size_t n, Packet& out);
// SYNC_WRITE to the broadcast ID: for servo k, data_length bytes at data[k * data_length].
bool build_sync_write(std::uint8_t address, std::uint8_t data_length, const std::uint8_t* ids,
                      const std::uint8_t* data, std::size_t count, Packet& out);
// Status packet as a servo sends it (for the emulator and tests).
bool build_status(std::uint8_t id, std::uint8_t error, const std::uint8_t* params,
                  std::size_t n_params, Packet& out);

inline std::uint16_t word(std::uint8_t lo, std::uint8_t hi) {
  return static_cast<std::uint16_t>(lo | (hi << 8));
}
inline std::uint8_t lo_byte(std::uint16_t v) { return static_cast<std::uint8_t>(v & 0xFF); }
inline std::uint8_t hi_byte(std::uint16_t v) { return static_cast<std::uint8_t>(v >> 8); }

}  // namespace hexapod::dynamixel
