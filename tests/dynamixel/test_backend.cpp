// DynamixelBackend against the two emulators running as real processes on pseudo-terminals.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "emulated_robot.hpp"
#include "hexapod/servo/units.hpp"
#include "wait.hpp"

namespace dx = hexapod::dynamixel;
using hexapod::kJoints;
using hexapod::hw::HwResult;
using hexapod::test::EmulatedRobot;
using hexapod::test::hold_for;
using hexapod::test::read_sync_log;
using hexapod::test::wait_for_sync_log;

namespace {
constexpr double kDeg = hexapod::kDegToRad;
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
const hexapod::hw::DiagStatus* find_diag(const std::vector<hexapod::hw::DiagStatus>& d, const std::string& name) {
  for (const auto& s : d) {
    if (s.name == name) return &s;
  }
  return nullptr;
}
std::string value_of(const hexapod::hw::DiagStatus& d, const std::string& key) {
  for (const auto& [k, v] : d.values) {
    if (k == key) return v;
  }
  return "";
}
}  // namespace

TEST_F(EmulatedRobot, StartFindsAllEighteenAndReadReturnsPositionsAndAttitude) {
  const auto servo_port = start_servos({"--initial", "600"});
  const auto imu_port = start_imu({"--roll", "5", "--pitch", "-3", "--yaw", "10", "--rate", "200"});
  auto backend = dx::make_dynamixel_backend(model_, options(servo_port, imu_port));
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  EXPECT_TRUE(backend->missing().empty());
  hexapod::hw::RobotState st;
  HwResult r = HwResult::kTimeout;
  const auto t0 = std::chrono::steady_clock::now();
  do {  // the IMU becomes valid with its first attitude frame
    r = backend->read(seconds_since(t0), st);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  } while (!st.imu.valid && seconds_since(t0) < 2.0);
  EXPECT_EQ(r, HwResult::kOk) << backend->last_error();
  for (std::size_t k = 0; k < kJoints; ++k) {
    EXPECT_NEAR(st.position[k], hexapod::servo::units_to_q(model_.joint(k), 600), 1e-12) << model_.joint(k).name;
  }
  ASSERT_TRUE(st.imu.valid);
  EXPECT_NEAR(st.imu.gamma, 5 * kDeg, 1e-3);
  EXPECT_NEAR(st.imu.beta, -3 * kDeg, 1e-3);
  EXPECT_NEAR(st.imu.phi, 10 * kDeg, 1e-3);
  EXPECT_NEAR(st.imu.linear_acceleration[2], 9.80665 * std::cos(5 * kDeg) * std::cos(3 * kDeg), 0.01);
  EXPECT_GT(st.seq, 0u);
  backend->stop();
}

TEST_F(EmulatedRobot, SilentServoIsNamedAndTorqueIsRefused) {
  const auto port = start_servos({"--silent", "14"});
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  EXPECT_EQ(backend->start(), HwResult::kTimeout);
  const int k = joint_of_id(14);
  ASSERT_GE(k, 0);
  const std::string name = model_.joint(static_cast<std::size_t>(k)).name;
  ASSERT_EQ(backend->missing().size(), 1u);
  EXPECT_EQ(backend->missing()[0], name + " (id 14)");
  EXPECT_NE(backend->last_error().find(name), std::string::npos) << backend->last_error();
  hexapod::hw::JointTargets t;
  EXPECT_EQ(backend->write(t), HwResult::kClosed);
  EXPECT_FALSE(backend->torque_on());
  hold_for(std::chrono::milliseconds(100));  // fixed: NOTHING may reach the bus meanwhile
  EXPECT_TRUE(read_sync_log(log_path()).empty());  // nothing, in particular no torque, reached the bus
}

TEST_F(EmulatedRobot, AllowPartialRunsWithoutTheMissingServo) {
  const auto port = start_servos({"--silent", "3"});
  auto o = options(port);
  o.allow_partial = true;
  auto backend = dx::make_dynamixel_backend(model_, o);
  ASSERT_EQ(backend->start(), HwResult::kOk);
  ASSERT_EQ(backend->missing().size(), 1u);
  hexapod::hw::RobotState st;
  backend->read(0.0, st);
  hexapod::hw::JointTargets t;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  const auto log = wait_for_sync_log(log_path(), 1);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0].address, 30);
  EXPECT_EQ(log[0].values.size(), kJoints - 1);
  for (const auto& [id, v] : log[0].values) EXPECT_NE(id, 3);
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* d = find_diag(diag, "servo " + model_.joint(static_cast<std::size_t>(joint_of_id(3))).name);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->level, hexapod::hw::DiagLevel::kError);
}

TEST_F(EmulatedRobot, WriteMovesTheVirtualServosWithOneSyncWrite) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  hexapod::hw::JointTargets t;
  for (std::size_t k = 0; k < kJoints; ++k) {
    const auto& j = model_.joint(k);
    t.position[k] = std::clamp(0.02 * static_cast<double>(k) - 0.2, j.lower, j.upper);
  }
  hexapod::hw::RobotState st;
  ASSERT_EQ(backend->read(0.0, st), HwResult::kOk);
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  EXPECT_TRUE(backend->torque_on());
  const auto t0 = std::chrono::steady_clock::now();
  double worst = 1e9;
  while (seconds_since(t0) < 3.0) {
    ASSERT_EQ(backend->read(seconds_since(t0), st), HwResult::kOk) << backend->last_error();
    ASSERT_EQ(backend->write(t), HwResult::kOk);
    worst = 0.0;
    for (std::size_t k = 0; k < kJoints; ++k) worst = std::max(worst, std::fabs(st.position[k] - t.position[k]));
    if (worst <= 1.5 / hexapod::servo::kUnitsPerRad + 1e-9) break;
  }
  // Within the compliance margin (1 unit, the manual's default: the servo stops there) of the
  // goal, which is the target rounded to the unit (half a unit).
  EXPECT_LE(worst, 1.5 / hexapod::servo::kUnitsPerRad + 1e-9);
  // The log shows the goals that reached the servos: goal first, then torque on, then goals.
  const auto log = wait_for_sync_log(log_path(), 3);
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log[0].address, 30);
  EXPECT_EQ(log[1].address, 24);
  for (const auto& [id, v] : log[1].values) EXPECT_EQ(v, 1);
  const auto& last = log.back();
  EXPECT_EQ(last.address, 30);
  ASSERT_EQ(last.values.size(), kJoints);
  for (const auto& [id, v] : last.values) {
    const auto k = static_cast<std::size_t>(joint_of_id(id));
    EXPECT_EQ(v, hexapod::servo::q_to_units(model_.joint(k), t.position[k]).units) << model_.joint(k).name;
  }
  // Bytes of a steady cycle: 18 READ_DATA (8 B) + 1 round-robin READ (8 B) + SYNC_WRITE
  // (8 + 18 * 3 = 62 B) out; 19 status packets of 10 B back.
  EXPECT_EQ(backend->metrics().tx_bytes_last, 19u * 8u + 62u);
  EXPECT_EQ(backend->metrics().rx_bytes_last, 19u * 10u);
  EXPECT_GT(backend->metrics().bus_time_mean, 0.0);
  backend->stop();
}

TEST_F(EmulatedRobot, NanNeverReachesTheBus) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::JointTargets t;
  t.position[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(backend->write(t), HwResult::kFault);
  EXPECT_NE(backend->last_error().find(model_.joint(7).name), std::string::npos) << backend->last_error();
  t.position[7] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(backend->write(t), HwResult::kFault);
  EXPECT_EQ(backend->metrics().rejected_writes, 2u);
  EXPECT_FALSE(backend->torque_on());
  // A good write afterwards is the first thing in the log: nothing went out before it.
  t.position[7] = 0.0;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  const auto log = wait_for_sync_log(log_path(), 2);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].address, 30);
  for (const auto& [id, v] : log[0].values) {
    const auto k = static_cast<std::size_t>(joint_of_id(id));
    EXPECT_EQ(v, hexapod::servo::q_to_units(model_.joint(k), 0.0).units);
  }
  EXPECT_EQ(log[1].address, 24);
}

TEST_F(EmulatedRobot, OverloadBitsGiveFaultNamedByJoint) {
  const auto port = start_servos({"--error", "14:0x20"});
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  EXPECT_EQ(backend->read(0.0, st), HwResult::kFault);
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* d = find_diag(diag, "servo " + model_.joint(static_cast<std::size_t>(joint_of_id(14))).name);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->level, hexapod::hw::DiagLevel::kError);
  EXPECT_EQ(d->message, "overload");
  const auto* other = find_diag(diag, "servo " + model_.joint(0).name);
  ASSERT_NE(other, nullptr);
  EXPECT_EQ(other->level, hexapod::hw::DiagLevel::kOk);
}

TEST_F(EmulatedRobot, RoundRobinReadsTemperatureAndVoltage) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  for (std::size_t i = 0; i < kJoints; ++i) ASSERT_EQ(backend->read(0.0, st), HwResult::kOk);
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  for (std::size_t k = 0; k < kJoints; ++k) {
    const auto* d = find_diag(diag, "servo " + model_.joint(k).name);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(value_of(*d, "temperature_c"), "36");  // emulator default
    EXPECT_EQ(std::stod(value_of(*d, "voltage_v")), 12.0);
  }
}

TEST_F(EmulatedRobot, CorruptedBytesAreRetriedAndNeverDecodedWrong) {
  const auto port = start_servos({"--corrupt-rate", "0.01", "--initial", "700", "--seed", "3"});
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  hexapod::hw::RobotState st;
  int ok = 0;
  for (int i = 0; i < 40; ++i) {
    const HwResult r = backend->read(0.0, st);
    ok += r == HwResult::kOk ? 1 : 0;
    for (std::size_t k = 0; k < kJoints; ++k) {
      ASSERT_NEAR(st.position[k], hexapod::servo::units_to_q(model_.joint(k), 700), 1e-12) << "cycle " << i;
    }
  }
  EXPECT_GE(ok, 35);  // retries recover almost every corrupted reply
  EXPECT_GT(backend->metrics().retries, 0u);
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* bus = find_diag(diag, "bus");
  ASSERT_NE(bus, nullptr);
  EXPECT_GT(std::stoul(value_of(*bus, "checksum_errors")) + std::stoul(value_of(*bus, "garbage_bytes")) +
                std::stoul(value_of(*bus, "length_errors")),
            0u);
}

TEST_F(EmulatedRobot, DeadServoCostsAtMostItsBudget) {
  const auto port = start_servos({"--silent", "9", "--silent-after", "0.5"});
  auto o = options(port);
  o.reply_timeout_us = 10000;
  o.retries = 1;
  o.dead_after = 2;
  o.probe_every = 1000;
  auto backend = dx::make_dynamixel_backend(model_, o);
  ASSERT_EQ(backend->start(), HwResult::kOk);
  // Until the emulator says servo 9 went silent (--silent-after 0.5 s on its own clock). Not by
  // read(): every read() is a cycle the dead-servo count below depends on.
  ASSERT_EQ(servos_->read_line(std::chrono::milliseconds(5000)), "silent: 9");
  hexapod::hw::RobotState st;
  const int k = joint_of_id(9);
  // Two cycles pay the full budget (2 attempts * 10 ms). The first is a timeout with the last good
  // position; silent for dead_after = 2 cycles, it is a fault and the position is unknown (NaN).
  for (int i = 0; i < 2; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(backend->read(0.0, st), i == 0 ? HwResult::kTimeout : HwResult::kFault) << "cycle " << i;
    EXPECT_LT(seconds_since(t0), 0.2);
    EXPECT_EQ(std::isnan(st.position[static_cast<std::size_t>(k)]), i == 1) << "cycle " << i;
  }
  const auto before = backend->metrics().timeouts;
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(backend->read(0.0, st), HwResult::kFault);
    EXPECT_TRUE(std::isnan(st.position[static_cast<std::size_t>(k)]));
    EXPECT_FALSE(std::isnan(st.position[static_cast<std::size_t>(joint_of_id(10))]));  // the others answer
  }
  EXPECT_EQ(backend->metrics().timeouts, before);  // now only probed every 1000 cycles
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* d = find_diag(diag, "servo " + model_.joint(static_cast<std::size_t>(k)).name);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->level, hexapod::hw::DiagLevel::kError) << d->message;
  EXPECT_NE(d->message.find("not answering"), std::string::npos) << d->message;
}

TEST_F(EmulatedRobot, StopGoesToTheSafePoseSlowlyThenTorqueOff) {
  const auto port = start_servos();
  auto o = options(port);
  o.stop_speed = 3.0;  // rad/s: keeps the test short
  auto backend = dx::make_dynamixel_backend(model_, o);
  ASSERT_EQ(backend->start(), HwResult::kOk);
  ASSERT_TRUE(backend->safe_pose().has_value());
  hexapod::hw::RobotState st;
  backend->read(0.0, st);
  hexapod::hw::JointTargets t;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  backend->stop();
  const auto log = wait_for_sync_log(log_path(), 6);
  ASSERT_GE(log.size(), 6u);
  // ... goal, torque on, moving speed, safe goal, moving speed back to 0 (maximum), torque off.
  const auto n = log.size();
  EXPECT_EQ(log[n - 4].address, 32);
  EXPECT_EQ(log[n - 4].values[0].second, hexapod::servo::dq_to_moving_speed(3.0));
  EXPECT_EQ(log[n - 3].address, 30);
  for (const auto& [id, v] : log[n - 3].values) {
    const auto k = static_cast<std::size_t>(joint_of_id(id));
    const double q = std::clamp((*backend->safe_pose())[k], model_.joint(k).lower, model_.joint(k).upper);
    EXPECT_EQ(v, hexapod::servo::q_to_units(model_.joint(k), q).units);
  }
  EXPECT_EQ(log[n - 2].address, 32);
  EXPECT_EQ(log[n - 1].address, 24);
  for (const auto& [id, v] : log[n - 1].values) EXPECT_EQ(v, 0);
  EXPECT_FALSE(backend->torque_on());
}

TEST_F(EmulatedRobot, VanishedServoPortGivesClosedPromptly) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  ASSERT_EQ(backend->read(0.0, st), HwResult::kOk);
  servos_->kill_now();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(backend->read(0.0, st), HwResult::kClosed);
  EXPECT_LT(seconds_since(t0), 0.5);
  EXPECT_FALSE(backend->last_error().empty());
  EXPECT_EQ(backend->read(0.0, st), HwResult::kClosed);
  hexapod::hw::JointTargets t;
  EXPECT_EQ(backend->write(t), HwResult::kClosed);
}

TEST_F(EmulatedRobot, VanishedImuPortGivesClosedPromptly) {
  const auto servo_port = start_servos();
  const auto imu_port = start_imu();
  auto backend = dx::make_dynamixel_backend(model_, options(servo_port, imu_port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  backend->read(0.0, st);
  imu_->kill_now();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(backend->read(0.0, st), HwResult::kClosed);
  EXPECT_LT(seconds_since(t0), 0.5);
  EXPECT_NE(backend->last_error().find("imu"), std::string::npos) << backend->last_error();
}

TEST_F(EmulatedRobot, ImuGoesStaleWhenFramesStopAndGarbageIsCounted) {
  const auto servo_port = start_servos();
  const auto imu_port = start_imu({"--garbage-rate", "0.3", "--rate", "100", "--stop-after", "0.5"});
  auto o = options(servo_port, imu_port);
  o.imu_stale_timeout = 0.1;
  auto backend = dx::make_dynamixel_backend(model_, o);
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  const auto t0 = std::chrono::steady_clock::now();
  bool was_valid = false;
  while (seconds_since(t0) < 0.4) {
    backend->read(seconds_since(t0), st);
    was_valid = was_valid || st.imu.valid;
  }
  EXPECT_TRUE(was_valid);
  // Until the emulator says its frames stopped (0.5 s on its own clock); not by read(): a read()
  // would drain the frames the next line drains.
  EXPECT_EQ(imu_->read_line(std::chrono::milliseconds(5000)).rfind("stopped sending", 0), 0u);
  backend->read(seconds_since(t0), st);  // drains the frames sent until then
  hold_for(std::chrono::milliseconds(200));  // fixed: a silence past the 0.1 s stale timeout
  EXPECT_EQ(backend->read(seconds_since(t0), st), HwResult::kOk);  // stale is not a bus failure
  EXPECT_FALSE(st.imu.valid);
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* d = find_diag(diag, "imu");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->level, hexapod::hw::DiagLevel::kStale);
  EXPECT_GT(std::stoul(value_of(*d, "garbage_bytes")) + std::stoul(value_of(*d, "checksum_errors")), 0u);
  EXPECT_GT(std::stoul(value_of(*d, "frames")), 10u);
}

TEST_F(EmulatedRobot, MissingPortIsAClearError) {
  auto backend = dx::make_dynamixel_backend(model_, options("/dev/ttyUSB_not_here"));
  EXPECT_EQ(backend->start(), HwResult::kClosed);
  EXPECT_NE(backend->last_error().find("/dev/ttyUSB_not_here"), std::string::npos);
}

TEST_F(EmulatedRobot, StartWritesEachServoTypesControlTableAndTheEmulatorTakesIt) {
  const auto port = start_servos();
  auto o = options(port);
  o.servo_control.rx28.table.cw_compliance_margin = 2;
  o.servo_control.rx28.table.ccw_compliance_margin = 3;
  o.servo_control.rx28.table.cw_compliance_slope = 64;
  o.servo_control.rx28.table.ccw_compliance_slope = 16;
  o.servo_control.rx28.table.punch = 40;
  o.servo_control.rx64.table.torque_limit = 900;  // 900 = 0x384
  o.servo_control.rx64.table.punch = 300;          // 300 = 0x12C
  auto backend = dx::make_dynamixel_backend(model_, o);
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  EXPECT_FALSE(backend->torque_on());  // the writes leave torque alone
  // Three WRITE_DATA per servo, each taken (the emulator logs only accepted writes).
  auto writes = hexapod::test::wait_for_write_log(log_path(), 3 * kJoints);
  ASSERT_EQ(writes.size(), kJoints);
  for (std::size_t k = 0; k < kJoints; ++k) {
    const auto& j = model_.joint(k);
    const bool rx64 = j.servo == hexapod::ServoType::RX64;
    const std::vector<std::string> expected =
        rx64 ? std::vector<std::string>{"26 1 1 32 32", "34 132 3", "48 44 1"}
             : std::vector<std::string>{"26 2 3 64 16", "34 255 3", "48 40 0"};
    EXPECT_EQ(writes[j.servo_id], expected) << j.name;
  }
}

TEST_F(EmulatedRobot, AControlTableValueTheServoRefusesFailsStart) {
  const auto port = start_servos();
  auto o = options(port);
  o.servo_control.rx64.table.cw_compliance_slope = 0;  // the manual's write range is 1..254
  auto backend = dx::make_dynamixel_backend(model_, o);
  EXPECT_EQ(backend->start(), HwResult::kFault);
  EXPECT_NE(backend->last_error().find("compliance margin and slope (26-29) refused (range error)"), std::string::npos)
      << backend->last_error();
  EXPECT_NE(backend->last_error().find("femur"), std::string::npos) << "names the RX-64 joint: " << backend->last_error();
}
// Issue 26 item 2: a register that does not read back what start() wrote (the emulator's servo 5
// acknowledges the write but keeps Alarm Shutdown at 0) refuses the start, naming servo and register.
TEST_F(EmulatedRobot, AnAlarmShutdownTheServoDoesNotKeepRefusesTheStartNamingServoAndRegister) {
  const auto port = start_servos({"--stuck", "5:18:0"});
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  EXPECT_EQ(backend->start(), HwResult::kFault);
  const std::string& why = backend->last_error();
  const std::string joint = model_.joint(static_cast<std::size_t>(joint_of_id(5))).name;
  EXPECT_NE(why.find(joint + " (id 5): alarm shutdown (18) reads 0 after writing 36"), std::string::npos) << why;
  // The write was made (the emulator logs the writes it acknowledged), only where it differed.
  const auto writes = hexapod::test::read_write_log(log_path());
  ASSERT_EQ(writes.count(5), 1u);
  EXPECT_EQ(std::count(writes.at(5).begin(), writes.at(5).end(), "18 36"), 1) << "alarm shutdown not written";
  for (const auto& [id, lines] : writes)
    EXPECT_EQ(std::count(lines.begin(), lines.end(), "18 36"), id == 5 ? 1 : 0) << "EEPROM written where equal, id " << id;
  EXPECT_TRUE(read_sync_log(log_path()).empty()) << "no goal and no torque after a refused start";
  hexapod::hw::JointTargets t;
  EXPECT_EQ(backend->write(t), HwResult::kClosed);
}

// Issue 26 item 2: the servos still hold torque (a gateway killed while standing): start() reads
// Torque Enable and present position; a hold keeps torque on at the present position without a
// torque write, and a relax turns torque off on every servo explicitly.
TEST_F(EmulatedRobot, TorqueFoundOnIsAdoptedAndARelaxTurnsItOffExplicitly) {
  const auto port = start_servos({"--torque-on", "--initial", "600"});
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  EXPECT_TRUE(backend->torque_found_on());
  EXPECT_TRUE(backend->torque_on());
  hexapod::hw::RobotState st;
  ASSERT_EQ(backend->read(0.0, st), HwResult::kOk);
  hexapod::hw::JointTargets t;
  t.position = st.position;  // hold where the joints are
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  t.torque_enable = false;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  EXPECT_FALSE(backend->torque_on());
  const auto log = wait_for_sync_log(log_path(), 2);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].address, 30);
  for (const auto& [id, v] : log[0].values) {  // where they are, or the joint limit nearest to it
    const auto& j = model_.joint(static_cast<std::size_t>(joint_of_id(id)));
    const double q = std::clamp(hexapod::servo::units_to_q(j, 600), j.lower, j.upper);
    EXPECT_EQ(v, hexapod::servo::q_to_units(j, q).units) << j.name;
  }
  EXPECT_EQ(log[1].address, 24);
  ASSERT_EQ(log[1].values.size(), kJoints);
  for (const auto& [id, v] : log[1].values) EXPECT_EQ(v, 0) << "id " << id;
}

TEST_F(EmulatedRobot, TorqueOffAtStartIsReadAsOff) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk) << backend->last_error();
  EXPECT_FALSE(backend->torque_found_on());
  hexapod::hw::JointTargets t;
  t.torque_enable = false;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  hold_for(std::chrono::milliseconds(100));  // fixed: NOTHING may reach the bus meanwhile
  EXPECT_TRUE(read_sync_log(log_path()).empty()) << "a torque write for servos already relaxed";
}

namespace {

// Issue 13: a SYNC_WRITE that cannot leave (the device stopped reading: the pty fills up) is a
// failed write, not OK, and the bus item says so at ERROR.
TEST_F(EmulatedRobot, ATimedOutSyncWriteIsAFailedWrite) {
  const auto port = start_servos();
  auto backend = dx::make_dynamixel_backend(model_, options(port));
  ASSERT_EQ(backend->start(), HwResult::kOk);
  hexapod::hw::RobotState st;
  ASSERT_EQ(backend->read(0.0, st), HwResult::kOk);
  hexapod::hw::JointTargets t;
  t.position = st.position;
  ASSERT_EQ(backend->write(t), HwResult::kOk);
  ::kill(servos_->pid(), SIGSTOP);  // nobody reads the bus any more
  HwResult r = HwResult::kOk;
  int writes = 0;
  const auto t0 = std::chrono::steady_clock::now();  // before the fix each write took its 50 ms timeout and said OK
  for (; writes < 20000 && r == HwResult::kOk && seconds_since(t0) < 5.0; ++writes) r = backend->write(t);  // 62 bytes each
  ::kill(servos_->pid(), SIGCONT);
  EXPECT_EQ(r, HwResult::kTimeout) << "after " << writes << " writes";
  std::vector<hexapod::hw::DiagStatus> diag;
  backend->diagnostics(diag);
  const auto* d = find_diag(diag, "bus");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->level, hexapod::hw::DiagLevel::kError) << d->message;
  EXPECT_EQ(d->message, "goal write timed out");
  std::printf("measured: the goal SYNC_WRITE timed out after %d writes to a stopped device\n", writes);
}

}  // namespace
