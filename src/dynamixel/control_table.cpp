// Start-up, per servo that answered the ping: read what the servo holds, write the control-table
// values the backend relies on, read them back.
//   1. READ_DATA 17-49 (one status packet): Alarm LED and Alarm Shutdown, Torque Enable, present
//      position, the position loop's registers. Torque found on is adopted (a gateway that ended
//      without relaxing the servos: a kill -9, an abort), so that a RELAX turns it off explicitly
//      and the gateway holds where the joints are instead of believing the robot relaxed.
//   2. WRITE_DATA, each status packet checked, of robot.yaml's servo_control values
//      (DynamixelOptions::servo_control, hexapod/servo/position_loop.hpp):
//        26-29  CW/CCW Compliance Margin, CW/CCW Compliance Slope   (one 4-byte write)
//        34-35  Torque Limit
//        48-49  Punch
//      RAM registers, so a servo forgets them at power-off: written on every start. And
//        17-18  Alarm LED, Alarm Shutdown (the fault policy relies on them, docs/hardware.md)
//      EEPROM: written only where they differ, to spare its write cycles.
//   3. READ_DATA 17-49 again: a register that does not hold what was written refuses the start,
//      naming the servo and the register; torque is left as it was found.
// Moving Speed (32) stays the backend's own (0 while walking, stop_speed on the way to the safe
// pose). Kept out of backend.cpp on purpose: start() calls write_control_table() once, after the pings.
#include <algorithm>
#include <array>
#include <chrono>
#include <string>

#include "backend_internal.hpp"

namespace hexapod::dynamixel {

namespace {

struct Block {
  std::uint8_t address;
  std::array<std::uint8_t, 4> data;
  std::size_t size;
  const char* name;
};

// The span of one READ_DATA: Alarm LED (17) to Punch (48-49).
constexpr std::uint8_t kSpanFirst = reg::kAlarmLed;
constexpr std::size_t kSpanSize = reg::kPunch + 2u - reg::kAlarmLed;
using Span = std::array<std::uint8_t, kSpanSize>;
std::uint8_t at(const Span& s, std::uint8_t address) { return s[address - kSpanFirst]; }

enum class Reply { kOk, kNone, kClosed };

// One WRITE_DATA and its status packet, with retries; error gets the status's error byte.
Reply write_and_confirm(serial::SerialPort& bus, PacketParser& parser, const Packet& p, std::uint8_t id,
                        int timeout_us, int retries, std::uint8_t& error) {
  for (int attempt = 0; attempt <= retries; ++attempt) {
    parser.reset();
    parser.expect(id, 0);
    bus.flush_input();
    if (bus.write_all(p.data(), p.size, 50) == serial::IoStatus::kClosed) return Reply::kClosed;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(timeout_us);
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::microseconds>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) break;
      std::array<std::uint8_t, 64> buf{};
      std::size_t got = 0;
      const auto st = bus.read_some(buf.data(), buf.size(), static_cast<int>((left + 999) / 1000), got);
      if (st == serial::IoStatus::kClosed || st == serial::IoStatus::kError) return Reply::kClosed;
      if (st == serial::IoStatus::kTimeout) break;
      parser.push(buf.data(), got);
      Frame reply;
      if (parser.next(reply)) {
        error = reply.code;
        return Reply::kOk;
      }
    }
  }
  return Reply::kNone;
}

std::string bytes_text(const std::uint8_t* b, std::size_t n) {
  std::string t;
  for (std::size_t i = 0; i < n; ++i) t += (i == 0 ? "" : " ") + std::to_string(int{b[i]});
  return t;
}

}  // namespace

hw::HwResult DynamixelBackend::write_control_table() {
  // Reads registers 17-49 of s into span; false (last_error_ and failed set) if it fails.
  hw::HwResult failed = hw::HwResult::kOk;
  const auto read_span = [&](Servo& s, const std::string& who, const char* when, Span& span) {
    Packet p;
    build_read(s.id, kSpanFirst, static_cast<std::uint8_t>(kSpanSize), p);
    Frame r;
    const Tx tx = transact(s, p, static_cast<int>(kSpanSize), r);
    if (tx == Tx::kOk) {
      note_error_bits(s, r.code);
      std::copy(r.params.begin(), r.params.begin() + static_cast<long>(kSpanSize), span.begin());
      return true;
    }
    if (tx != Tx::kClosed) last_error_ = who + ": no status packet for the read of registers 17-49 " + when;
    failed = tx == Tx::kClosed ? hw::HwResult::kClosed : hw::HwResult::kTimeout;
    return false;
  };
  set_torque(false);  // until read
  for (std::size_t k = 0; k < kJoints; ++k) {
    Servo& s = servos_[k];
    const JointSpec& joint = model_.joint(k);
    if (!s.present) continue;  // start() names them
    const std::string who = joint.name + " (id " + std::to_string(joint.servo_id) + ")";
    Span found{};
    if (!read_span(s, who, "at start", found)) break;
    s.torque = at(found, reg::kTorqueEnable) != 0;
    s.position = word(at(found, reg::kPresentPosition), at(found, reg::kPresentPosition + 1));
    s.have_position = true;
    s.goal = s.position;  // adopted torque holds here until the first goal
    torque_found_ = torque_found_ || s.torque;

    const servo::ServoSettings& set = joint.servo == ServoType::RX64 ? options_.servo_control.rx64 : options_.servo_control.rx28;
    const servo::ControlTable& t = set.table;
    const Block blocks[] = {
        {reg::kCwComplianceMargin,
         {t.cw_compliance_margin, t.ccw_compliance_margin, t.cw_compliance_slope, t.ccw_compliance_slope},
         4,
         "compliance margin and slope (26-29)"},
        {reg::kTorqueLimit, {lo_byte(t.torque_limit), hi_byte(t.torque_limit), 0, 0}, 2, "torque limit (34-35)"},
        {reg::kPunch, {lo_byte(t.punch), hi_byte(t.punch), 0, 0}, 2, "punch (48-49)"},
        {reg::kAlarmLed, {set.alarm_led, 0, 0, 0}, 1, "alarm LED (17)"},
        {reg::kAlarmShutdown, {set.alarm_shutdown, 0, 0, 0}, 1, "alarm shutdown (18)"},
    };
    for (const Block& b : blocks) {
      const bool eeprom = b.address < reg::kTorqueEnable;
      if (eeprom && std::equal(b.data.begin(), b.data.begin() + static_cast<long>(b.size), &found[b.address - kSpanFirst]))
        continue;
      Packet p;
      build_write(s.id, b.address, b.data.data(), b.size, p);
      std::uint8_t error = 0;
      const Reply r = write_and_confirm(*bus_, parser_, p, s.id, options_.reply_timeout_us, options_.retries, error);
      if (r == Reply::kClosed) last_error_ = bus_->last_error();
      if (r == Reply::kNone) last_error_ = who + ": no status packet for the " + b.name + " write";
      if (r == Reply::kOk && has(error, ErrorBit::kRange)) last_error_ = who + ": " + b.name + " refused (range error)";
      if (r != Reply::kOk || has(error, ErrorBit::kRange)) {
        failed = r == Reply::kClosed ? hw::HwResult::kClosed : (r == Reply::kNone ? hw::HwResult::kTimeout : hw::HwResult::kFault);
        break;
      }
    }
    if (failed != hw::HwResult::kOk) break;

    Span now{};
    if (!read_span(s, who, "after the writes", now)) break;
    for (const Block& b : blocks) {
      const std::uint8_t* got = &now[b.address - kSpanFirst];
      if (std::equal(b.data.begin(), b.data.begin() + static_cast<long>(b.size), got)) continue;
      const bool locked = b.address < reg::kTorqueEnable && at(now, reg::kLock) != 0;
      last_error_ = who + ": " + b.name + " reads " + bytes_text(got, b.size) + " after writing " +
                    bytes_text(b.data.data(), b.size) +
                    (locked ? ": its EEPROM is locked (Lock, register 47, is 1): power the servo off and on"
                            : ": the servo did not take the value: check or replace it") +
                    "; not running with it, torque left as found (" + (s.torque ? "on" : "off") + ")";
      failed = hw::HwResult::kFault;
      break;
    }
    if (failed != hw::HwResult::kOk) break;
  }
  if (failed != hw::HwResult::kOk) {
    close_ports();
    return failed;
  }
  return hw::HwResult::kOk;
}

}  // namespace hexapod::dynamixel
