// The IMU link: the JY-901 behind its Arduino, configured at start-up and drained every cycle.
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

// Opens the IMU's port and, when asked, sets its output rate and content (unlock, write, save).
HwResult DynamixelBackend::open_imu() {
  if (options_.imu_port.empty()) return HwResult::kOk;
  std::string err;
  imu_port_ = serial::SerialPort::open(options_.imu_port, {options_.imu_baud, options_.low_latency}, err);
  if (!imu_port_) {
    last_error_ = "imu: " + err;
    close_ports();
    return HwResult::kClosed;
  }
  std::vector<wit::Command> cmds;
  std::uint16_t code = 0;
  if (options_.imu_rate_hz > 0.0) {
    if (!wit::rate_code(options_.imu_rate_hz, code)) {
      last_error_ = "imu: output rate " + std::to_string(options_.imu_rate_hz) + " Hz is not one the JY-901 offers";
      close_ports();
      return HwResult::kClosed;
    }
    cmds.push_back(wit::write_register(wit::cmd::kRrate, code));
  }
  if (options_.imu_configure_content) {
    cmds.push_back(wit::write_register(wit::cmd::kRsw, wit::cmd::kContentAcc | wit::cmd::kContentGyro |
                                                           wit::cmd::kContentAngle | wit::cmd::kContentQuaternion));
  }
  if (!cmds.empty()) {
    cmds.insert(cmds.begin(), wit::unlock());
    cmds.push_back(wit::save());
    for (const auto& c : cmds) {
      if (imu_port_->write_all(c.data(), c.size(), kWriteTimeoutMs) != serial::IoStatus::kOk) {
        last_error_ = "imu: configuration write failed: " + imu_port_->last_error();
        close_ports();
        return HwResult::kClosed;
      }
    }
  }
  return HwResult::kOk;
}

HwResult DynamixelBackend::read_imu(double now, hw::RobotState& out) {
  HwResult result = HwResult::kOk;
  if (imu_port_ && !imu_closed_) {
    for (int chunk = 0; chunk < 16; ++chunk) {  // bounded: at most 16 * 256 bytes per cycle
      std::array<std::uint8_t, 256> buf{};
      std::size_t got = 0;
      const auto st = imu_port_->read_some(buf.data(), buf.size(), 0, got);
      if (st == serial::IoStatus::kClosed || st == serial::IoStatus::kError) {
        imu_closed_ = true;
        last_error_ = "imu: " + imu_port_->last_error();
        break;
      }
      if (st != serial::IoStatus::kOk) break;
      wit_parser_.push(buf.data(), got);
      wit::WitFrame f;
      while (wit_parser_.next(f)) imu_.apply(f, now);
      if (got < buf.size()) break;
    }
  }
  if (imu_closed_) result = HwResult::kClosed;
  out.imu = imu_port_ ? imu_.sample(now) : hw::ImuSample{};
  return result;
}

}  // namespace hexapod::dynamixel
