// hexapod_gateway's servo options: command-line overrides of robot.yaml's servo_control section
// (hexapod/servo/config.hpp), applied to both servo types, and the simulated bus latency. The
// sim runs the result; the Dynamixel backend writes it to every servo at start-up.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "hexapod/servo/config.hpp"

namespace hexapod::service {

struct ServoControlFlags {
  int compliance_margin = -1;  // CW and CCW, position units; < 0: robot.yaml's
  int compliance_slope = -1;   // CW and CCW, register value (7 steps: 2, 4, ..., 128)
  int punch = -1;              // of 1023 x stall torque
  int torque_limit = -1;       // of 1023 x stall torque
  double backlash_deg = -1.0;  // gear play
};

// Adds --compliance-margin --compliance-slope --punch --torque-limit --backlash-deg, and
// --bus-latency-ms (into bus_latency, s: the simulator's SimOptions::bus_latency).
void add_servo_control_options(CLI::App& app, ServoControlFlags& flags, double& bus_latency);
// robot.yaml's servo_control with the flags applied. Throws servo::ConfigError.
servo::ServoControl servo_control(const std::string& robot_file, const ServoControlFlags& flags);

}  // namespace hexapod::service
