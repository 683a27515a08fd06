// Issue 13 on the emulated bus: no motion without a command (items 1) and validity end to end
// (item 2). The unmodified hexapod_gateway --backend dynamixel on the emulators' ptys; what
// reached the virtual servos is read back from the servo emulator's --log.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "system_fixture.hpp"
#include "wait.hpp"

namespace hexapod::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace topics = dds::topics;
namespace profiles = dds::profiles;

constexpr int kGoalPosition = 30;  // RX control table addresses
constexpr int kTorqueEnable = 24;

// Index of the first sync line writing `address` (with every value == value if value >= 0), or -1.
int first_line(const std::vector<SyncLine>& log, int address, int value = -1) {
  for (std::size_t n = 0; n < log.size(); ++n) {
    if (log[n].address != address) continue;
    if (value < 0 || std::all_of(log[n].values.begin(), log[n].values.end(), [&](auto& v) { return v.second == value; }))
      return static_cast<int>(n);
  }
  return -1;
}

class DynamixelSafety : public SystemFixture {
 protected:
  // Waits for a JointState with all 18 joints; false after 10 s.
  bool wait_for_joint_state(dds::Reader<sensor_msgs::msg::JointState>& js, sensor_msgs::msg::JointState& s) {
    const auto end = Clock::now() + std::chrono::seconds(10);
    while (Clock::now() < end) {
      if (js.take_latest(s) && s.position().size() == kJoints) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return false;
  }
};

// Item 1: the gateway used to turn torque on at once and stand up 1 s later on its own.
TEST_F(DynamixelSafety, NoGoalAndNoTorqueBeforeTheFirstJointCommand) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot({}, {}, /*control=*/false));
  sensor_msgs::msg::JointState s;
  ASSERT_TRUE(wait_for_joint_state(js, s)) << gateway_output();
  hold_for(milliseconds(1500));  // fixed: NOTHING may move, past the safe timeout (1 s) that used to stand it up
  const auto before = read_sync_log(servo_log());
  EXPECT_EQ(first_line(before, kGoalPosition), -1) << "a goal was written before any joint command";
  EXPECT_EQ(first_line(before, kTorqueEnable, 1), -1) << "torque on before any joint command";
  ASSERT_TRUE(js.take_latest(s));  // the state is still published, read from the servos
  EXPECT_EQ(s.position().size(), kJoints);

  // The first joint command: goals, and torque on only after the first goal.
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  const auto after = wait_for_sync_log(servo_log(), 10, 5000);
  const int goal = first_line(after, kGoalPosition), torque = first_line(after, kTorqueEnable, 1);
  ASSERT_GE(goal, 0) << "no goal after the control service started";
  ASSERT_GE(torque, 0) << "torque never on";
  EXPECT_GT(torque, goal) << "torque on before the first goal";
}

// Item 1 with the control service running: it starts relaxed, and publishes joint commands (the
// standing pose) from its first joint state on; the gateway keeps torque off until STAND, and
// RELAX turns torque off again.
TEST_F(DynamixelSafety, TorqueOnlyBetweenStandAndRelaxOfTheControlService) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot());
  sensor_msgs::msg::JointState s;
  ASSERT_TRUE(wait_for_joint_state(js, s)) << gateway_output();
  hold_for(milliseconds(1500));  // fixed: no goal and no torque may reach the bus while relaxed
  const auto before = read_sync_log(servo_log());
  EXPECT_EQ(first_line(before, kGoalPosition), -1) << "a goal was written while the gait was relaxed";
  EXPECT_EQ(first_line(before, kTorqueEnable, 1), -1) << "torque on while the gait was relaxed";
  ASSERT_EQ(stand_when_ready(), 0);
  hold_for(milliseconds(1000));  // fixed: a standing second, in which torque must not go off (checked below)
  std::vector<SyncLine> standing;
  ASSERT_TRUE(wait_until(
      [&] {
        standing = read_sync_log(servo_log());
        return first_line(standing, kGoalPosition) >= 0 && first_line(standing, kTorqueEnable, 1) >= 0;
      },
      std::chrono::seconds(10)))
      << "no goal and torque on in the servo log within 10 s of stand\n" << gateway_output();
  const int goal = first_line(standing, kGoalPosition), on = first_line(standing, kTorqueEnable, 1);
  ASSERT_GE(goal, 0) << "no goal after stand";
  EXPECT_GT(on, goal) << "torque on before the first goal";
  EXPECT_EQ(first_line(standing, kTorqueEnable, 0), -1) << "torque off while standing";
  ASSERT_EQ(cmd({"relax"}), 0);
  std::vector<SyncLine> relaxed = read_sync_log(servo_log());
  for (const auto end = Clock::now() + std::chrono::seconds(3); first_line(relaxed, kTorqueEnable, 0) < 0 && Clock::now() < end;) {
    std::this_thread::sleep_for(milliseconds(20));
    relaxed = read_sync_log(servo_log());
  }
  const int off = first_line(relaxed, kTorqueEnable, 0);
  EXPECT_GT(off, on) << "RELAX did not turn torque off";
  // SIGTERM while relaxed moves nothing: no torque on again on the way out.
  gateway_->signal(SIGTERM);
  ASSERT_EQ(gateway_->wait(std::chrono::seconds(10)).value_or(-1), 0) << gateway_output();
  const auto all = read_sync_log(servo_log());
  int last_on = -1;
  for (std::size_t n = 0; n < all.size(); ++n)
    last_on = first_line({all[n]}, kTorqueEnable, 1) == 0 ? static_cast<int>(n) : last_on;
  EXPECT_LT(last_on, off) << "torque on again after RELAX";
}

// Item 1, the explicit option: torque on where the joints are (the emulator's 512 units).
TEST_F(DynamixelSafety, AtStartHoldHoldsWhereTheJointsAre) {
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway({"--at-start", "hold"});
  const auto log = wait_for_sync_log(servo_log(), 10, 10000);
  const int goal = first_line(log, kGoalPosition);
  ASSERT_GE(goal, 0) << gateway_output();
  EXPECT_GT(first_line(log, kTorqueEnable, 1), goal);
  std::vector<int> goals;
  for (const auto& line : log)
    if (line.address == kGoalPosition)
      for (const auto& v : line.values) goals.push_back(v.second);
  ASSERT_FALSE(goals.empty());
  EXPECT_GE(*std::min_element(goals.begin(), goals.end()), 511) << "a servo was sent away from where it was";
  EXPECT_LE(*std::max_element(goals.begin(), goals.end()), 513) << "a servo was sent away from where it was";
}

// Item 1: losing the commands holds, then the relax safe state turns torque off.
TEST_F(DynamixelSafety, TheRelaxSafeStateTurnsTorqueOff) {
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway({"--safe-state", "relax", "--safe-timeout", "0.3"});
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  hold_for(milliseconds(2000));  // fixed: the rate-limited stand-up, commanded: torque must NOT go off
  ASSERT_EQ(first_line(read_sync_log(servo_log()), kTorqueEnable, 0), -1) << "torque off while commanded";
  control_->signal(SIGKILL);
  const auto log = wait_for_sync_log(servo_log(), read_sync_log(servo_log()).size() + 1, 5000);
  std::vector<SyncLine> now = log;
  for (const auto end = Clock::now() + std::chrono::seconds(5); first_line(now, kTorqueEnable, 0) < 0 && Clock::now() < end;) {
    std::this_thread::sleep_for(milliseconds(50));
    now = read_sync_log(servo_log());
  }
  EXPECT_GE(first_line(now, kTorqueEnable, 0), 0) << "no torque off after the commands stopped\n" << gateway_output();
}

// Item 2: a servo that stops answering is a fault: ERROR naming the joint, NaN in its JointState
// position, the goals held, and the control service holds the gait naming the joint.
TEST_F(DynamixelSafety, ASilentServoIsAFaultNamingTheJointWithANanPosition) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  constexpr double kSilentAfter = 6.0;
  const auto t0 = Clock::now();
  ASSERT_NO_FATAL_FAILURE(start_robot({"--silent", "14", "--silent-after", std::to_string(kSilentAfter)}));
  const auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_LT(since(), kSilentAfter - 1.0) << "start-up too slow for this test's schedule";
  const std::size_t k = 13;  // FR2_femur, servo 14
  ASSERT_EQ(model_.joint(k).name, "FR2_femur");

  bool nan_seen = false;
  std::string servo_message, gateway_message, gait_reason;
  sensor_msgs::msg::JointState s;
  hexapod_msgs::msg::GaitState g;
  for (const auto end = Clock::now() + std::chrono::seconds(15);
       Clock::now() < end && !(nan_seen && !servo_message.empty() && !gateway_message.empty() && !gait_reason.empty());) {
    while (js.take_latest(s))
      if (s.position().size() == kJoints && std::isnan(s.position()[k])) nan_seen = true;
    diagnostics.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& d) {
      for (const auto& st : d.status()) {
        if (st.name() == "hexapod/gateway: servo FR2_femur" && st.level() == 2) servo_message = st.message();
        if (st.name() == "hexapod/gateway" && st.level() == 2) gateway_message = st.message();
      }
    });
    while (gait.take_latest(g))
      if (g.fault() && g.fault_reason().find("FR2_femur") != std::string::npos) gait_reason = g.fault_reason();
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_TRUE(nan_seen) << "the silent joint's position was not marked invalid";
  EXPECT_NE(servo_message.find("not answering"), std::string::npos) << servo_message;
  EXPECT_NE(gateway_message.find("FR2_femur"), std::string::npos) << gateway_message;
  EXPECT_NE(gait_reason.find("FR2_femur"), std::string::npos) << "the gait did not hold naming the joint: " << g.fault_reason();
  EXPECT_EQ(g.phase(), 5) << "gait not in its fault hold";
  std::string why;
  EXPECT_NE(cmd({"walk", "--controller", "none"}, &why), 0) << "walk accepted with a silent servo";
  ASSERT_EQ(gateway_->wait(milliseconds(0)), std::nullopt) << gateway_output();
  // The goals held from 1 s after the servo went silent (the emulator's clock starts after t0).
  while (since() < kSilentAfter + 3.0) std::this_thread::sleep_for(milliseconds(50));
  std::vector<SyncLine> held;
  for (const auto& [t, line] : read_sync_log_timed(servo_log()))
    if (line.address == kGoalPosition && t > kSilentAfter + 1.0) held.push_back(line);
  ASSERT_GT(held.size(), 10u);  // 25 Hz for up to 2 s, minus the probes of the silent servo
  for (const auto& l : held) EXPECT_EQ(l.values, held.front().values) << "goal moved with a servo silent";
}

// Item 2: when the IMU port vanishes, the servos still get their safe stop (torque off) before the
// gateway exits with the hardware exit code.
TEST_F(DynamixelSafety, AVanishedImuPortStillTurnsTheServosTorqueOff) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway({"--at-start", "hold"});  // torque on without a control service
  sensor_msgs::msg::JointState s;
  ASSERT_TRUE(wait_for_joint_state(js, s)) << gateway_output();
  ASSERT_GE(first_line(wait_for_sync_log(servo_log(), 3, 5000), kTorqueEnable, 1), 0) << gateway_output();
  imu_->kill_now();
  const auto rc = gateway_->wait(std::chrono::seconds(10));
  ASSERT_TRUE(rc.has_value()) << "gateway still running 10 s after its IMU port vanished";
  EXPECT_EQ(*rc, 3) << gateway_output();
  const auto log = read_sync_log(servo_log());
  const int on = first_line(log, kTorqueEnable, 1), off = first_line(log, kTorqueEnable, 0);
  EXPECT_GT(off, on) << "the servos were left with torque on\n" << gateway_output();
}

// Issue 26 item 2: gateway and control killed (-9) while the robot stands. The servos keep torque
// and their goals; the restarted gateway reads Torque Enable, holds where the joints are, and the
// restarted control's RELAX turns torque off on all 18 (it used to write nothing: the gateway
// believed torque off, and the robot stayed stiff while the operator thought it relaxed).
TEST_F(DynamixelSafety, AfterAKillOfGatewayAndControlTheRestartedPairRelaxesAllEighteen) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot());
  ASSERT_EQ(stand_when_ready(), 0);
  std::vector<SyncLine> log;
  ASSERT_TRUE(wait_until(  // standing: torque on and goals after it
      [&] {
        log = read_sync_log(servo_log());
        const int on = first_line(log, kTorqueEnable, 1);
        return on >= 0 && static_cast<int>(log.size()) > on + 10;
      },
      std::chrono::seconds(10)))
      << "not standing within 10 s of stand\n" << gateway_output();
  gateway_->signal(SIGKILL);
  control_->signal(SIGKILL);
  ASSERT_TRUE(gateway_->wait(std::chrono::seconds(5)).has_value());
  ASSERT_TRUE(control_->wait(std::chrono::seconds(5)).has_value());
  gateway_.reset();  // before the restart: a Child removes its output files as it goes
  control_.reset();
  log = read_sync_log(servo_log());
  const std::size_t before = log.size();
  std::vector<std::pair<int, int>> held;  // the last goals of the killed gateway
  for (const auto& l : log)
    if (l.address == kGoalPosition) held = l.values;
  ASSERT_EQ(held.size(), kJoints);
  ASSERT_NE(log.back().address, kTorqueEnable) << "the killed gateway relaxed the servos";
  sensor_msgs::msg::JointState s;
  while (js.take_latest(s)) {
  }

  start_gateway();
  start_control();
  const auto gateway_status = [&] {
    const auto rc = gateway_->wait(milliseconds(0));
    return (rc ? "restarted gateway exited with " + std::to_string(*rc) : std::string("restarted gateway running")) +
           "\n" + gateway_output();
  };
  ASSERT_TRUE(wait_for_joint_state(js, s)) << gateway_status();
  // The restarted gateway holds where the joints are: goals within 3 units of the killed one's,
  // and no torque off before RELAX.
  std::vector<SyncLine> after;
  EXPECT_TRUE(wait_until(
      [&] {
        after = read_sync_log(servo_log());
        return after.size() >= before + 5;
      },
      std::chrono::seconds(10)))
      << "the restarted gateway writes no goals: it believes torque off; " << gateway_status();
  for (std::size_t n = before; n < after.size(); ++n) {
    ASSERT_EQ(after[n].address, kGoalPosition) << "line " << n << ": only goals before RELAX";
    ASSERT_EQ(after[n].values.size(), kJoints);
    for (std::size_t k = 0; k < kJoints; ++k) {
      EXPECT_EQ(after[n].values[k].first, held[k].first);
      EXPECT_NEAR(after[n].values[k].second, held[k].second, 3) << "id " << held[k].first << " moved from where it stood";
    }
  }
  EXPECT_NE(gateway_output().find("already hold torque"), std::string::npos) << gateway_status();

  std::string why;
  ASSERT_EQ(cmd({"relax"}, &why), 0) << why;
  std::vector<SyncLine> relaxed;
  const bool off = wait_until(
      [&] {
        relaxed = read_sync_log(servo_log());
        for (std::size_t n = before; n < relaxed.size(); ++n)
          if (relaxed[n].address == kTorqueEnable) return true;
        return false;
      },
      std::chrono::seconds(5));
  ASSERT_TRUE(off) << "RELAX after the restart left torque on: no Torque Enable write reached the servos; "
                   << gateway_status();
  std::vector<std::pair<int, int>> torque;
  for (std::size_t n = before; n < relaxed.size() && torque.empty(); ++n)
    if (relaxed[n].address == kTorqueEnable) torque = relaxed[n].values;
  ASSERT_EQ(torque.size(), kJoints) << "torque off on some servos only";
  for (const auto& [id, v] : torque) EXPECT_EQ(v, 0) << "id " << id;
}

}  // namespace
}  // namespace hexapod::test
