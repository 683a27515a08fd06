// The virtual servos answer as the manual says (the integration tests rely on them).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hexapod/protocol/packet_parser.hpp"
#include "hexapod/emulator/servo_bus_emulator.hpp"

namespace dx = hexapod::dynamixel;

namespace {
dx::Frame instruction(const dx::Packet& p) {
  dx::PacketParser parser;
  parser.push(p.data(), p.size);
  dx::Frame f;
  EXPECT_TRUE(parser.next(f));
  return f;
}
}  // namespace

TEST(ServoBusEmulator, AnswersPingAndReadAsTheManual) {
  dx::EmulatorOptions o;
  o.temperature = 0x20;
  dx::ServoBusEmulator bus(o);
  dx::Packet p;
  std::vector<std::uint8_t> out;
  dx::build_ping(1, p);
  const double delay = bus.handle(instruction(p), out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}));
  EXPECT_DOUBLE_EQ(delay, 500e-6);  // factory return delay 250 * 2 us
  out.clear();
  dx::build_read(1, dx::reg::kPresentTemperature, 1, p);
  bus.handle(instruction(p), out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB}));
}

TEST(ServoBusEmulator, SyncWriteMovesAtMovingSpeedAndSilentServosIgnoreIt) {
  dx::EmulatorOptions o;
  o.silent = {2};
  dx::ServoBusEmulator bus(o);
  std::vector<std::string> log;
  bus.on_write = [&](const std::string& l) { log.push_back(l); };
  dx::Packet p;
  std::vector<std::uint8_t> out;
  const std::uint8_t ids[2] = {1, 2};
  const std::uint8_t goal[4] = {0x00, 0x03, 0x00, 0x03};  // 768
  dx::build_sync_write(dx::reg::kGoalPosition, 2, ids, goal, 2, p);
  bus.handle(instruction(p), out);
  const std::uint8_t on[2] = {1, 1};
  dx::build_sync_write(dx::reg::kTorqueEnable, 1, ids, on, 2, p);
  bus.handle(instruction(p), out);
  EXPECT_TRUE(out.empty());  // broadcast: no status packets
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0], "sync 30 2 1:768 2:768");
  // Beyond margin + slope (33 units) the unloaded servo turns at its no-load speed: 360 deg/s *
  // 0.1 s = 36 deg = 122.8 units, less the half of the backlash (0.33 / 2 deg = 0.563 units) the
  // motor side crosses before it meets the output.
  bus.step(0.1);
  const auto& s1 = *bus.find(1);
  EXPECT_NEAR(s1.position, 512 + (36.0 - 0.165) * 1023.0 / 300.0, 1e-6);
  EXPECT_NEAR(bus.find(2)->position, 512.0, 1e-12);  // dead servo did not take the goal
  for (int i = 0; i < 20; ++i) bus.step(0.1);
  // Settled within the compliance margin (1 unit), no longer moving.
  EXPECT_LE(std::fabs(768.0 - std::round(bus.find(1)->position)), 1.0);
  EXPECT_EQ(bus.find(1)->table[dx::reg::kMoving], 0);
}

TEST(ServoBusEmulator, FactoryTableHoldsTheManualsLoopValues) {
  dx::ServoBusEmulator bus(dx::EmulatorOptions{});
  const auto& t = bus.find(5)->table;
  EXPECT_EQ(t[dx::reg::kCwComplianceMargin], 1);
  EXPECT_EQ(t[dx::reg::kCcwComplianceMargin], 1);
  EXPECT_EQ(t[dx::reg::kCwComplianceSlope], 32);
  EXPECT_EQ(t[dx::reg::kCcwComplianceSlope], 32);
  EXPECT_EQ(dx::word(t[dx::reg::kPunch], t[dx::reg::kPunch + 1]), 32);
  EXPECT_EQ(dx::word(t[dx::reg::kTorqueLimit], t[dx::reg::kTorqueLimit + 1]), 1023);
}

TEST(ServoBusEmulator, LoopRegisterWritesAreRangeCheckedAsTheManualSays) {
  dx::ServoBusEmulator bus(dx::EmulatorOptions{});
  std::vector<std::string> log;
  bus.on_write = [&](const std::string& l) { log.push_back(l); };
  dx::Packet p;
  std::vector<std::uint8_t> out;
  auto write = [&](std::uint8_t address, std::vector<std::uint8_t> data) {
    out.clear();
    dx::build_write(4, address, data.data(), data.size(), p);
    bus.handle(instruction(p), out);
    EXPECT_EQ(out.size(), 6u);
    return out.size() == 6u ? out[4] : std::uint8_t{0xFF};
  };
  const auto range = static_cast<std::uint8_t>(dx::ErrorBit::kRange);
  EXPECT_EQ(write(dx::reg::kCwComplianceSlope, {0}), range);     // slopes are 1..254
  EXPECT_EQ(write(dx::reg::kCcwComplianceMargin, {255}), range);  // margins 0..254
  EXPECT_EQ(write(dx::reg::kPunch, {0x00, 0x04}), range);         // 1024
  EXPECT_EQ(write(dx::reg::kTorqueLimit, {0x00, 0x04}), range);
  EXPECT_EQ(dx::ServoBusEmulator::control_table(*bus.find(4)).cw_compliance_slope, 32);  // unchanged
  EXPECT_TRUE(log.empty());
  EXPECT_EQ(write(dx::reg::kCwComplianceMargin, {4, 5, 64, 16}), 0);
  EXPECT_EQ(write(dx::reg::kPunch, {0x40, 0x00}), 0);
  const hexapod::servo::ControlTable t = dx::ServoBusEmulator::control_table(*bus.find(4));
  EXPECT_EQ(t.cw_compliance_margin, 4);
  EXPECT_EQ(t.ccw_compliance_margin, 5);
  EXPECT_EQ(t.cw_compliance_slope, 64);
  EXPECT_EQ(t.ccw_compliance_slope, 16);
  EXPECT_EQ(t.punch, 64);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0], "write 4 26 4 5 64 16");
}

TEST(ServoBusEmulator, PresentPositionIsTheSharedLoopsUnloadedMotion) {
  // The emulator runs servo::unloaded_step on its registers: the same call on the same values
  // gives the same present position, step for step, with a Moving Speed and a wider margin.
  dx::EmulatorOptions o;
  o.ids = {1};
  o.max_speed_dps = 280.0;  // RX-64
  o.backlash_deg = 0.5;
  dx::ServoBusEmulator bus(o);
  dx::Packet p;
  std::vector<std::uint8_t> out;
  const std::uint8_t loop[4] = {6, 6, 16, 16};
  dx::build_write(1, dx::reg::kCwComplianceMargin, loop, 4, p);
  bus.handle(instruction(p), out);
  const std::uint8_t goal_speed[4] = {0x20, 0x03, 200, 0};  // goal 800, moving speed 200
  dx::build_write(1, dx::reg::kGoalPosition, goal_speed, 4, p);
  bus.handle(instruction(p), out);
  const std::uint8_t on = 1;
  dx::build_write(1, dx::reg::kTorqueEnable, &on, 1, p);
  bus.handle(instruction(p), out);

  hexapod::servo::ControlTable t;
  t.cw_compliance_margin = t.ccw_compliance_margin = 6;
  t.cw_compliance_slope = t.ccw_compliance_slope = 16;
  t.moving_speed = 200;
  const hexapod::servo::MotorSpec m{2.5, hexapod::deg_to_rad(280.0), hexapod::deg_to_rad(0.5)};
  hexapod::servo::LoopState s;
  double present = 512.0;
  hexapod::servo::hold(present, s);
  for (int i = 0; i < 3000; ++i) {
    bus.step(1e-3);
    hexapod::servo::unloaded_step(t, m, 800, 1e-3, s, present);
    ASSERT_DOUBLE_EQ(bus.find(1)->position, present) << "step " << i;
  }
  EXPECT_LE(std::fabs(800.0 - std::round(present)), 6.0);  // settled within the wider margin
  EXPECT_GT(std::fabs(800.0 - std::round(present)), 1.0);  // and not closer: no load, no torque inside it
}

TEST(ServoBusEmulator, RangeAndInstructionErrors) {
  dx::ServoBusEmulator bus(dx::EmulatorOptions{});
  dx::Packet p;
  std::vector<std::uint8_t> out;
  const std::uint8_t too_far[2] = {0x00, 0x04};  // 1024
  dx::build_write(3, dx::reg::kGoalPosition, too_far, 2, p);
  bus.handle(instruction(p), out);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[4], static_cast<std::uint8_t>(dx::ErrorBit::kRange));
  out.clear();
  dx::build_packet(3, 0x42, nullptr, 0, p);
  bus.handle(instruction(p), out);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[4], static_cast<std::uint8_t>(dx::ErrorBit::kInstruction));
}
