// The `servo_control:` section of config/robot.yaml: per servo type, the control-table values the
// Dynamixel gateway writes to every servo at start-up (src/dynamixel/control_table.cpp) and the
// simulator and the bus emulator run (position_loop.hpp), plus the gear backlash (not a register).
//   servo_control:
//     RX-28: {cw_compliance_margin: 1, ccw_compliance_margin: 1, cw_compliance_slope: 32,
//             ccw_compliance_slope: 32, punch: 32, torque_limit: 1023, backlash_deg: 0.33,
//             alarm_led: 36, alarm_shutdown: 36}
//     RX-64: {...}
// A missing section or key keeps the default (the e-manual's initial value; backlash chosen, see
// position_loop.hpp); an unknown key or a value outside the manual's write range is an error.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "hexapod/servo/position_loop.hpp"

namespace hexapod::servo {

inline constexpr double kDefaultBacklashDeg = 0.33;  // chosen: [MX-64]'s 20 arcmin, see position_loop.hpp

// Alarm registers (EEPROM, 17-18): error bits that blink the LED / turn the servo's torque off by
// itself. 36 = overheating | overload, the factory value docs/hardware.md's fault policy relies on.
inline constexpr std::uint8_t kFactoryAlarm = 36;

struct ServoSettings {
  ControlTable table;
  double backlash_deg = kDefaultBacklashDeg;
  std::uint8_t alarm_led = kFactoryAlarm;       // addr 17, 0..127
  std::uint8_t alarm_shutdown = kFactoryAlarm;  // addr 18, 0..127
};

struct ServoControl {
  ServoSettings rx28;
  ServoSettings rx64;
};

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ConfigError naming file and field.
ServoControl parse_servo_control(const std::string& yaml_text, const std::string& source);
ServoControl load_servo_control(const std::string& path);
// Throws ConfigError if a table is outside the manual's ranges or a backlash is negative.
void validate(const ServoControl& c);

}  // namespace hexapod::servo
