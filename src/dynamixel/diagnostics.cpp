// What the backend reports on /diagnostics: one status per servo, the bus and the IMU.
#include "backend_internal.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace hexapod::dynamixel {

using hw::DiagLevel;
using hw::DiagStatus;
using hw::HwResult;

void DynamixelBackend::diagnostics(std::vector<DiagStatus>& out) const {
  const auto num = [](auto v) { return std::to_string(v); };
  for (const auto& s : servos_) {
    DiagStatus d;
    d.name = "servo " + s.joint->name;
    d.hardware_id = "dynamixel id " + num(int{s.id});
    const std::uint8_t fault = s.error & kFaultBits;
    if (!s.present) {
      d.level = DiagLevel::kError;
      d.message = "did not answer the start-up ping";
    } else if (s.dead) {  // an ERROR: the gateway holds, the joint's position is NaN
      d.level = DiagLevel::kError;
      d.message = "not answering (" + num(s.failures) + " cycles), position invalid";
    } else if (fault != 0) {
      d.level = DiagLevel::kError;
      d.message = error_names(s.error);
    } else if (s.error != 0) {
      d.level = DiagLevel::kWarn;
      d.message = error_names(s.error);
    } else {
      d.message = "ok";
    }
    d.values = {{"error", error_names(s.error)},
                {"errors_seen", error_names(s.error_seen)},
                {"position_units", num(int{s.position})},
                {"goal_units", num(int{s.goal})},
                {"temperature_c", s.have_status ? num(int{s.temperature}) : "unknown"},
                {"voltage_v", s.have_status ? num(s.voltage / 10.0) : "unknown"},
                {"load_fraction", num(servo::signed_magnitude(s.load) / 1023.0)},
                {"timeouts", num(s.timeouts)},
                {"bus_errors", num(s.bus_errors)},
                {"limit_clamps", num(s.limit_clamps)},
                {"range_clamps", num(s.range_clamps)},
                {"torque", s.torque ? "on" : "off"}};
    out.push_back(std::move(d));
  }
  DiagStatus bus;
  bus.name = "bus";
  bus.hardware_id = options_.servo_port;
  bus.level = started_ ? (metrics_.timeouts > 0 ? DiagLevel::kWarn : DiagLevel::kOk) : DiagLevel::kError;
  bus.message = started_ ? "running" : (last_error_.empty() ? "not started" : last_error_);
  if (started_ && write_failed_) {  // an ERROR: the gateway holds (its fault text names the bus)
    bus.level = DiagLevel::kError;
    bus.message = "goal write timed out";
  }
  const auto& ps = parser_.stats();
  bus.values = {{"baud", num(options_.servo_baud)},
                {"low_latency", bus_ ? bus_->low_latency_note() : "closed"},
                {"cycles", num(metrics_.cycles)},
                {"bus_time_last_ms", num(metrics_.bus_time_last * 1e3)},
                {"bus_time_mean_ms", num(metrics_.bus_time_mean * 1e3)},
                {"bus_time_max_ms", num(metrics_.bus_time_max * 1e3)},
                {"period_last_ms", num(metrics_.period_last * 1e3)},
                {"period_mean_ms", num(metrics_.period_mean * 1e3)},
                {"bytes_per_cycle", num(metrics_.bytes_per_cycle_mean)},
                {"tx_bytes_last", num(metrics_.tx_bytes_last)},
                {"rx_bytes_last", num(metrics_.rx_bytes_last)},
                {"transactions", num(metrics_.transactions)},
                {"timeouts", num(metrics_.timeouts)},
                {"retries", num(metrics_.retries)},
                {"checksum_errors", num(ps.checksum_errors)},
                {"length_errors", num(ps.length_errors)},
                {"wrong_id", num(ps.wrong_id)},
                {"garbage_bytes", num(ps.garbage_bytes)},
                {"rejected_writes", num(metrics_.rejected_writes)},
                {"torque", torque_on() ? "on" : "off"},
                {"torque_found_at_start", torque_found_ ? "on" : "off"}};
  out.push_back(std::move(bus));
  DiagStatus imu;
  imu.name = "imu";
  imu.hardware_id = options_.imu_port.empty() ? "none" : options_.imu_port;
  const auto& ws = wit_parser_.stats();
  if (options_.imu_port.empty()) {
    imu.level = DiagLevel::kWarn;
    imu.message = "no IMU port configured";
  } else if (imu_closed_) {
    imu.level = DiagLevel::kError;
    imu.message = "port closed";
  } else if (!last_.imu.valid) {
    imu.level = DiagLevel::kStale;
    imu.message = "no attitude frame within " + num(options_.imu_stale_timeout) + " s";
  } else {
    imu.message = "ok";
  }
  imu.values = {{"frames", num(ws.frames)},
                {"checksum_errors", num(ws.checksum_errors)},
                {"garbage_bytes", num(ws.garbage_bytes)},
                {"temperature_c", num(imu_.temperature())},
                {"quaternion", imu_.has_quaternion() ? "from device" : "from Euler angles"}};
  out.push_back(std::move(imu));
}

}  // namespace hexapod::dynamixel
