#include "hexapod/emulator/servo_bus_emulator.hpp"

#include <algorithm>
#include <cmath>

#include "hexapod/servo/units.hpp"

namespace hexapod::dynamixel {

namespace {
// RX-28 factory values of the EEPROM area (e-manual), the rest zero.
void factory_table(std::array<std::uint8_t, reg::kTableSize>& t, std::uint8_t id,
                   const EmulatorOptions& o) {
  t.fill(0);
  t[reg::kModelNumber] = 28;
  t[2] = 24;  // firmware version
  t[reg::kId] = id;
  t[reg::kBaudRate] = 1;  // 1 Mbps
  t[reg::kReturnDelayTime] = o.return_delay;
  t[reg::kCcwAngleLimit] = 0xFF;
  t[reg::kCcwAngleLimit + 1] = 0x03;
  t[reg::kHighestTemperature] = 80;
  t[reg::kLowestVoltage] = 60;
  t[reg::kHighestVoltage] = 190;
  t[reg::kMaxTorque] = 0xFF;
  t[reg::kMaxTorque + 1] = 0x03;
  t[reg::kStatusReturnLevel] = 2;
  t[reg::kAlarmLed] = 36;
  t[reg::kAlarmShutdown] = 36;  // overheating | overload
  t[reg::kTorqueLimit] = 0xFF;
  t[reg::kTorqueLimit + 1] = 0x03;
  t[reg::kGoalPosition] = lo_byte(o.initial_position);
  t[reg::kGoalPosition + 1] = hi_byte(o.initial_position);
  t[reg::kPresentVoltage] = o.voltage;
  t[reg::kPresentTemperature] = o.temperature;
  // Position loop registers at their e-manual initial values (servo::ControlTable's defaults).
  const servo::ControlTable loop;
  t[reg::kCwComplianceMargin] = loop.cw_compliance_margin;
  t[reg::kCcwComplianceMargin] = loop.ccw_compliance_margin;
  t[reg::kCwComplianceSlope] = loop.cw_compliance_slope;
  t[reg::kCcwComplianceSlope] = loop.ccw_compliance_slope;
  t[reg::kPunch] = lo_byte(loop.punch);
  t[reg::kPunch + 1] = hi_byte(loop.punch);
  t[reg::kTorqueEnable] = o.torque_on ? 1 : 0;
}

// The registers that keep their value whatever is written (EmulatorOptions::stuck).
void apply_stuck(std::array<std::uint8_t, reg::kTableSize>& t, std::uint8_t id, const EmulatorOptions& o) {
  for (const auto& [where, value] : o.stuck)
    if (where.first == id && where.second >= 0 && where.second < static_cast<int>(reg::kTableSize))
      t[static_cast<std::size_t>(where.second)] = value;
}

// Status return level (register 16): 0 answers PING only, 1 also READ_DATA, 2 everything.
bool answers(std::uint8_t level, Instruction i) {
  if (i == Instruction::kPing) return true;
  if (i == Instruction::kReadData) return level >= 1;
  return level >= 2;
}
}  // namespace

ServoBusEmulator::ServoBusEmulator(const EmulatorOptions& options)
    : options_(options), rng_(options.seed) {
  std::vector<int> ids = options.ids;
  if (ids.empty()) {
    for (int i = 1; i <= 18; ++i) ids.push_back(i);
  }
  for (int id : ids) {
    VirtualServo s;
    s.id = static_cast<std::uint8_t>(id);
    factory_table(s.table, s.id, options);
    apply_stuck(s.table, s.id, options);
    s.position = options.initial_position;
    s.silent = std::find(options.silent.begin(), options.silent.end(), id) != options.silent.end();
    const auto e = options.errors.find(id);
    if (e != options.errors.end()) s.forced_error = e->second;
    s.motor = servo::MotorSpec{2.5, deg_to_rad(options.max_speed_dps), deg_to_rad(options.backlash_deg)};
    servo::hold(s.position, s.loop);
    sync_present(s);
    servos_.push_back(s);
  }
}

VirtualServo* ServoBusEmulator::find(int id) {
  for (auto& s : servos_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

void ServoBusEmulator::sync_present(VirtualServo& s) {
  const auto p = static_cast<std::uint16_t>(std::clamp(std::lround(s.position), 0L, 1023L));
  s.table[reg::kPresentPosition] = lo_byte(p);
  s.table[reg::kPresentPosition + 1] = hi_byte(p);
}

servo::ControlTable ServoBusEmulator::control_table(const VirtualServo& s) {
  const auto& t = s.table;
  servo::ControlTable c;
  c.cw_compliance_margin = t[reg::kCwComplianceMargin];
  c.ccw_compliance_margin = t[reg::kCcwComplianceMargin];
  c.cw_compliance_slope = t[reg::kCwComplianceSlope];
  c.ccw_compliance_slope = t[reg::kCcwComplianceSlope];
  c.max_torque = word(t[reg::kMaxTorque], t[reg::kMaxTorque + 1]);
  c.moving_speed = static_cast<std::uint16_t>(word(t[reg::kMovingSpeed], t[reg::kMovingSpeed + 1]) & 0x3FF);
  c.torque_limit = word(t[reg::kTorqueLimit], t[reg::kTorqueLimit + 1]);
  c.punch = word(t[reg::kPunch], t[reg::kPunch + 1]);
  return c;
}

void ServoBusEmulator::step(double dt) {
  constexpr double kMaxStep = 1e-3;  // s: the loop's step, so that a late call cannot overshoot
  for (auto& s : servos_) {
    double speed = 0.0;  // units/s over the last step
    if (s.table[reg::kTorqueEnable] == 0) {
      servo::hold(s.position, s.loop);  // torque off: the loop restarts where the output is
    } else {
      const servo::ControlTable table = control_table(s);
      const auto goal = static_cast<std::uint16_t>(
          std::min<int>(word(s.table[reg::kGoalPosition], s.table[reg::kGoalPosition + 1]), servo::kMaxPosition));
      const long n = dt > 0.0 ? static_cast<long>(std::ceil(dt / kMaxStep - 1e-9)) : 0;
      for (long i = 0; i < n; ++i) speed = servo::unloaded_step(table, s.motor, goal, dt / static_cast<double>(n), s.loop, s.position);
    }
    const auto sp = static_cast<std::uint16_t>(std::min(1023.0, std::round(std::fabs(speed) / (servo::kMovingSpeedUnitRadS * servo::kUnitsPerRad))));
    const std::uint16_t reg_speed = static_cast<std::uint16_t>(speed < 0 && sp > 0 ? (sp | 0x400) : sp);
    s.table[reg::kPresentSpeed] = lo_byte(reg_speed);
    s.table[reg::kPresentSpeed + 1] = hi_byte(reg_speed);
    s.table[reg::kMoving] = sp > 0 ? 1 : 0;
    sync_present(s);
  }
}

void ServoBusEmulator::reply(VirtualServo& s, std::uint8_t error, const std::uint8_t* params,
                             std::size_t n, std::vector<std::uint8_t>& out) {
  Packet p;
  build_status(s.id, static_cast<std::uint8_t>(error | s.forced_error), params, n, p);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t i = 0; i < p.size; ++i) {
    std::uint8_t b = p.bytes[i];
    if (options_.corrupt_rate > 0.0 && u(rng_) < options_.corrupt_rate) {
      b = static_cast<std::uint8_t>(byte(rng_));
      ++corrupted_;
    }
    out.push_back(b);
  }
}

std::uint8_t ServoBusEmulator::write_table(VirtualServo& s, std::uint8_t address,
                                           const std::uint8_t* data, std::size_t n) {
  if (std::size_t{address} + n > reg::kTableSize) return static_cast<std::uint8_t>(ErrorBit::kRange);
  if (address < 3 && n > 0) return static_cast<std::uint8_t>(ErrorBit::kRange);  // model number is read-only
  // Range checks on the writes a controller makes (the servo rejects the whole write): goal
  // position and the position loop's registers, as the manual's write ranges say.
  auto next = s.table;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = address + i;
    if (a >= reg::kPresentPosition && a <= reg::kMoving) continue;  // read-only area
    next[a] = data[i];
  }
  VirtualServo probe;
  probe.table = next;
  if (word(next[reg::kGoalPosition], next[reg::kGoalPosition + 1]) > 1023 || *servo::check(control_table(probe)) != '\0')
    return static_cast<std::uint8_t>(ErrorBit::kRange);
  s.table = next;
  if (s.table[reg::kTorqueEnable] > 1) s.table[reg::kTorqueEnable] = 1;
  apply_stuck(s.table, s.id, options_);  // acknowledged all the same
  return 0;
}

double ServoBusEmulator::handle(const Frame& f, std::vector<std::uint8_t>& out) {
  const bool broadcast = f.id == kBroadcastId;
  const auto instr = static_cast<Instruction>(f.code);
  if (instr == Instruction::kSyncWrite) {
    if (!broadcast || f.n_params < 2) return 0.0;
    const std::uint8_t address = f.params[0];
    const std::size_t len = f.params[1];
    if (len == 0 || (f.n_params - 2) % (len + 1) != 0) return 0.0;  // malformed: ignored as the servos do
    std::string line = "sync " + std::to_string(address) + " " + std::to_string(len);
    for (std::size_t j = 2; j < f.n_params; j += len + 1) {
      VirtualServo* s = find(f.params[j]);
      const std::uint8_t* d = &f.params[j + 1];
      line += " " + std::to_string(f.params[j]) + ":";
      if (len == 2) {
        line += std::to_string(word(d[0], d[1]));
      } else {  // bytes joined with '/': "1/1/32/32" for the compliance registers
        for (std::size_t b = 0; b < len; ++b) line += (b == 0 ? "" : "/") + std::to_string(d[b]);
      }
      if (s != nullptr && !s->silent) write_table(*s, address, d, len);
    }
    if (on_write) on_write(line);
    return 0.0;
  }
  std::vector<VirtualServo*> targets;
  if (broadcast) {
    for (auto& s : servos_) targets.push_back(&s);
  } else if (VirtualServo* s = find(f.id)) {
    targets.push_back(s);
  }
  double delay = 0.0;
  for (VirtualServo* s : targets) {
    if (s->silent) continue;
    std::uint8_t error = 0;
    std::array<std::uint8_t, reg::kTableSize> params{};
    std::size_t n = 0;
    switch (instr) {
      case Instruction::kPing:
        break;
      case Instruction::kReadData: {
        if (f.n_params != 2) {
          error = static_cast<std::uint8_t>(ErrorBit::kInstruction);
          break;
        }
        const std::size_t a = f.params[0], len = f.params[1];
        if (a + len > reg::kTableSize || len == 0) {
          error = static_cast<std::uint8_t>(ErrorBit::kRange);
          break;
        }
        std::copy(s->table.begin() + static_cast<long>(a), s->table.begin() + static_cast<long>(a + len), params.begin());
        n = len;
        break;
      }
      case Instruction::kWriteData: {
        if (f.n_params < 2) {
          error = static_cast<std::uint8_t>(ErrorBit::kInstruction);
          break;
        }
        error = write_table(*s, f.params[0], &f.params[1], f.n_params - 1u);
        if (on_write && error == 0) {
          std::string line = "write " + std::to_string(s->id) + " " + std::to_string(f.params[0]);
          for (std::size_t i = 1; i < f.n_params; ++i) line += " " + std::to_string(f.params[i]);
          on_write(line);
        }
        break;
      }
      default:
        error = static_cast<std::uint8_t>(ErrorBit::kInstruction);
        break;
    }
    if (broadcast || !answers(s->table[reg::kStatusReturnLevel], instr)) continue;  // no status packet
    reply(*s, error, params.data(), n, out);
    delay = 2e-6 * s->table[reg::kReturnDelayTime];
  }
  return delay;
}

}  // namespace hexapod::dynamixel
