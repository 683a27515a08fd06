// The Dynamixel RX-28 / RX-64 position loop, in one place for the MuJoCo simulator
// (src/sim/servo.cpp) and the servo bus emulator (src/emulator/servo_bus_emulator.cpp), so the
// simulated and the emulated servo cannot drift apart. Pure: no heap.
//
// Sources (ROBOTIS e-manual; the figures marked "manual" are theirs, "chosen" are ours):
//   [RX-28]  https://emanual.robotis.com/docs/en/dxl/rx/rx-28/  "RX-28" (control table, initial values)
//   [RX-64]  https://emanual.robotis.com/docs/en/dxl/rx/rx-64/  "RX-64" (same control table)
//   [SLOPE]  the Compliance Slope section of both pages (e-manual include
//            control_table_compliance_slope.md): 7 steps, "data representative value".
//   [RX-64 UM] Dynamixel RX-64 User Manual (ROBOTIS, 2006), p. 16 compliance graph (A/D: CCW/CW
//            Compliance Slope, B/C: CCW/CW Compliance Margin, E: Punch; x: position error, y:
//            output torque) and Example 19 ("Compliance Slope = 0x40 (about 18.8 deg)": the
//            slope is a width in position units); p. 18 the write ranges.
//   [MX-64]  https://emanual.robotis.com/docs/kr/dxl/mx/mx-64  "MX-64": backlash 20 arcmin (0.33 deg).
//
// The model, per servo (positions in 10-bit units, 0..1023 over 300 deg, CCW positive):
//   1. Profile (Moving Speed, addr 32-33, 0.111 rpm per unit [RX-28]): 0 means "the motor's maximum
//      without speed control" (manual): the set-point is the goal. Otherwise the set-point moves
//      towards the goal at that speed, at most the no-load speed.
//   2. Sensing: the loop sees the present position rounded to the 10-bit unit (resolution 0.29 deg,
//      manual).
//   3. Compliance (addr 26-29, 48-49, 34-35): e = set-point - sensed position.
//        |e| <= margin                  -> no torque
//        margin < |e| < margin + slope   -> punch + (limit - punch) * (|e| - margin) / slope
//        |e| >= margin + slope           -> limit (Torque Limit / 1023 of the stall torque)
//      towards the goal. Punch (minimum current, manual) and the torque limit are fractions of
//      1023 of the stall torque ([RX-28] Torque Limit: "unit about 0.1 %"); punch above the limit
//      gives the limit. The slope register is replaced by its representative value 2, 4, ..., 128
//      ([SLOPE]: written 25, 16 is used) and read as the width of the ramp in position units
//      ([RX-64 UM] Example 19), so the default 32 ramps over 32 units = 9.4 deg.
//      CW / CCW: named for the side of the goal the present position lies on, as the compliance
//      graph of [RX-64 UM] draws them: present position below the goal (clockwise of it, e > 0)
//      uses the CW margin and slope, above it (e < 0) the CCW ones. Our reading; the defaults are
//      symmetric, so it matters only for asymmetric settings.
//   4. Motor (DC motor line): torque = command * stall - (stall / no_load_speed) * speed. The
//      simulator gets the second term from the joint damping of the MJCF (integrated implicitly by
//      MuJoCo, see back_emf_damping()); an unloaded motor turns at command * no_load_speed.
//   5. Backlash (chosen: the RX manuals give none; 0.33 deg is what [MX-64], same 200:1 gear train
//      size, states): the motor side moves within +-backlash/2 of the output; the motor's torque
//      reaches the output only while the gap is closed in the torque's direction. The motor side
//      is massless: with a command it turns at command * no_load_speed until it meets the output,
//      without one it stays put until the output pushes it.
#pragma once

#include <cstdint>

#include "hexapod/servo/units.hpp"

namespace hexapod::servo {


// The control-table values that shape the position loop, in register units. Defaults: the
// e-manual's initial values, the same for RX-28 and RX-64 ([RX-28], [RX-64]).
struct ControlTable {
  std::uint8_t cw_compliance_margin = 1;    // addr 26, position units, 0..254
  std::uint8_t ccw_compliance_margin = 1;   // addr 27
  std::uint8_t cw_compliance_slope = 32;    // addr 28, 1..254, 7 steps (compliance_slope_width)
  std::uint8_t ccw_compliance_slope = 32;   // addr 29
  std::uint16_t max_torque = 1023;          // addr 14-15 (EEPROM): Torque Limit's power-up value
  std::uint16_t moving_speed = 0;           // addr 32-33, 0.111 rpm per unit, 0 = no speed control
  std::uint16_t torque_limit = 1023;        // addr 34-35, of 1023 x stall torque
  std::uint16_t punch = 32;                 // addr 48-49, of 1023 x stall torque
};

// Physical figures of one servo type (robot.yaml `servos:`, backlash from `servo_control:`).
struct MotorSpec {
  double stall_torque = 0.0;   // N m at the output
  double no_load_speed = 0.0;  // rad/s at the output
  double backlash = 0.0;       // rad, total free play between motor side and output
};

// Empty if the values are inside the manual's write ranges ([RX-64 UM] p. 18: margins 0..254,
// slopes 1..254, the 16-bit ones 0..1023); otherwise the first bad register by name.
const char* check(const ControlTable& t);
// Empty if stall torque and no-load speed are > 0 and backlash >= 0, all finite.
const char* check(const MotorSpec& m);

// The representative value of a Compliance Slope register [SLOPE]: 0..3 -> 2, 4..7 -> 4,
// 8..15 -> 8, 16..31 -> 16, 32..63 -> 32, 64..127 -> 64, 128..255 -> 128.
int compliance_slope_width(std::uint8_t raw);

// The loop's torque command, a fraction of the stall torque in [-1, 1], for a position error
// e = set-point - sensed position (position units; > 0 drives counter-clockwise).
double compliance_torque(const ControlTable& t, double error_units);

// N m s/rad: the DC motor line's slope, stall torque / no-load speed.
inline double back_emf_damping(const MotorSpec& m) { return m.stall_torque / m.no_load_speed; }

// Position units per second the set-point may move at: Moving Speed, capped by the no-load
// speed; 0 (no speed control) gives a negative value, meaning "the set-point is the goal".
double profile_speed(const ControlTable& t, const MotorSpec& m);

// The loop's state between two calls (a servo's RAM, not a register).
struct LoopState {
  double setpoint = 512.0;  // position units, where the profile is
  double gap = 0.0;         // position units, motor side minus output side, within +-backlash/2
};

// Puts the loop at rest holding `present` (torque enable, power-up): set-point there, gap 0.
void hold(double present_units, LoopState& s);

// One step of dt seconds with the output under load (the simulator): the present output
// position and speed (position units, units/s) in, the torque reaching the output (N m, CCW
// positive) out. The speed-dependent term of the DC motor line is the caller's (the MJCF damping).
double loaded_step(const ControlTable& t, const MotorSpec& m, std::uint16_t goal, double present_units,
                   double output_speed_units, double dt, LoopState& s);

// One step of dt seconds with nothing on the output (the bus emulator): the output moves only
// while the motor pushes it, at command * no-load speed. Moves present_units; returns the
// output's speed over the step (units/s).
double unloaded_step(const ControlTable& t, const MotorSpec& m, std::uint16_t goal, double dt, LoopState& s,
                     double& present_units);

}  // namespace hexapod::servo
