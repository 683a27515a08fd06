// The RX-28/RX-64's units, one definition for the Dynamixel backend, the simulator and the bus
// emulator. The servo spans 300 deg over 0..1023 with 512 at its centre; the robot description
// maps q to the servo's own angle as
//   servo angle = direction * q + zero_offset   (JointSpec, config/robot.yaml).
// Speed and load registers are sign-magnitude: bits 0-9 magnitude, bit 10 set = clockwise.
// Rules every user shares: a goal that is not finite is never converted (kNotFinite, and the
// caller refuses it with HwResult::kFault); one outside 0..1023 is clamped and reported.
#pragma once

#include <cstdint>

#include "hexapod/core/model.hpp"
#include "hexapod/core/units.hpp"

namespace hexapod::servo {

inline constexpr std::uint16_t kMaxPosition = 1023;
inline constexpr std::uint16_t kCentrePosition = 512;
inline constexpr std::uint16_t kMaxRegister = 1023;  // Moving Speed, Torque Limit, Punch, Max Torque
inline constexpr double kRangeRad = 300.0 * kDegToRad;
inline constexpr double kUnitsPerRad = 1023.0 / kRangeRad;                // about 195.4
inline constexpr double kMovingSpeedUnitRadS = 0.111 * 2.0 * kPi / 60.0;  // 0.111 rpm per unit

enum class ConvertStatus {
  kOk,
  kClamped,    // the angle lies outside 0..1023; the nearest end was used
  kNotFinite,  // NaN or infinity: nothing may be sent
};
const char* to_string(ConvertStatus s);

struct PositionUnits {
  std::uint16_t units = kCentrePosition;
  ConvertStatus status = ConvertStatus::kOk;
};

// q (rad) <-> position units without rounding: the servo model's continuous position.
double q_to_servo_units(const JointSpec& joint, double q);
double servo_units_to_q(const JointSpec& joint, double units);

// Rounds to the nearest unit and clamps to 0..1023 (reported, never silent).
PositionUnits q_to_units(const JointSpec& joint, double q);
double units_to_q(const JointSpec& joint, std::uint16_t units);

// Signed sign-magnitude register value (speed, load): positive counter-clockwise.
inline int signed_magnitude(std::uint16_t raw) {
  const int magnitude = raw & 0x3FF;
  return (raw & 0x400) != 0 ? -magnitude : magnitude;
}
// Present speed register -> joint velocity dq/dt (rad/s).
double speed_to_dq(const JointSpec& joint, std::uint16_t raw);
// Present load register -> fraction of maximum torque in -1..1, in the joint's sense.
double load_to_fraction(const JointSpec& joint, std::uint16_t raw);
// Joint speed (rad/s, > 0) -> moving speed register; 0 means "maximum" on the RX, so the
// result is at least 1.
std::uint16_t dq_to_moving_speed(double dq);

}  // namespace hexapod::servo
