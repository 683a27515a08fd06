#include "hexapod/service/servo_options.hpp"

namespace hexapod::service {

void add_servo_control_options(CLI::App& app, ServoControlFlags& f, double& bus_latency) {
  const char* group = "Servos (override robot.yaml servo_control, both types)";
  app.add_option("--compliance-margin", f.compliance_margin, "CW and CCW Compliance Margin (26-27), position units (manual default 1)")
      ->check(CLI::Range(0, 254))->group(group);
  app.add_option("--compliance-slope", f.compliance_slope, "CW and CCW Compliance Slope (28-29), 1..254 in 7 steps (manual default 32)")
      ->check(CLI::Range(1, 254))->group(group);
  app.add_option("--punch", f.punch, "Punch (48-49), of 1023 x stall torque (manual default 32)")->check(CLI::Range(0, 1023))->group(group);
  app.add_option("--torque-limit", f.torque_limit, "Torque Limit (34-35), of 1023 x stall torque (manual default 1023)")
      ->check(CLI::Range(0, 1023))->group(group);
  app.add_option("--backlash-deg", f.backlash_deg, "sim: gear backlash, deg (chosen default 0.33)")->check(CLI::Range(0.0, 10.0))->group(group);
  app.add_option_function<double>(
         "--bus-latency-ms", [&bus_latency](double ms) { bus_latency = 1e-3 * ms; },
         "sim: time from a command to the servos, ms (default: one loop period)")
      ->check(CLI::Range(0.0, 1000.0))->group(group);
}

servo::ServoControl servo_control(const std::string& robot_file, const ServoControlFlags& f) {
  servo::ServoControl c = servo::load_servo_control(robot_file);
  for (servo::ServoSettings* s : {&c.rx28, &c.rx64}) {
    servo::ControlTable& t = s->table;
    if (f.compliance_margin >= 0) t.cw_compliance_margin = t.ccw_compliance_margin = static_cast<std::uint8_t>(f.compliance_margin);
    if (f.compliance_slope >= 0) t.cw_compliance_slope = t.ccw_compliance_slope = static_cast<std::uint8_t>(f.compliance_slope);
    if (f.punch >= 0) t.punch = static_cast<std::uint16_t>(f.punch);
    if (f.torque_limit >= 0) t.torque_limit = static_cast<std::uint16_t>(f.torque_limit);
    if (f.backlash_deg >= 0.0) s->backlash_deg = f.backlash_deg;
  }
  servo::validate(c);
  return c;
}

}  // namespace hexapod::service
