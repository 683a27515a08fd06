// Whole-system tests: gateway (loopback) and control as separate processes over Fast DDS.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "hexapod/core/kinematics.hpp"
#include "robot.hpp"
#include "robot_fixture.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using hexapod::test::hold_for;
using hexapod::test::wait_until;

class Loop : public RobotFixture {};

TEST_F(Loop, WalkCommandCyclesThroughTheGaitStepsAndTheMonitorSeesIt) {
  auto stability = ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader);
  auto commands = ctx_->create_reader<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.reader);
  start_gateway();
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background", "--controller", "linear-small", "--gait-period", "0.8"}), 0);
  // The monitor runs past many participant announcement periods (250 ms in the profiles): a
  // discovery packet lost under load is repeated within it.
  Child monitor(
      {bin("hexapod_monitor"), "--profile", "hexapod_participant_loopback", "--json", "--duration", "4.5", "--refresh", "0.5"},
      dds::test::temp_path("monitor.err"), dds::test::temp_path("monitor.out"));

  std::vector<std::uint8_t> phases;
  std::size_t n_commands = 0;
  std::uint64_t last_state_seq = 0;
  bool seq_increasing = true;
  hexapod_msgs::msg::StabilityState s;
  hexapod_msgs::msg::JointCommand c;
  const auto end = Clock::now() + std::chrono::seconds(3);
  while (Clock::now() < end) {
    while (stability.take_latest(s))
      if (phases.empty() || phases.back() != s.phase()) phases.push_back(s.phase());
    while (commands.take_latest(c)) {
      ++n_commands;
      EXPECT_EQ(c.position().size(), kJoints);
      seq_increasing = seq_increasing && c.state_seq() > last_state_seq;
      last_state_seq = c.state_seq();
    }
    std::this_thread::sleep_for(milliseconds(2));
  }
  EXPECT_TRUE(seq_increasing);
  EXPECT_GT(n_commands, 100u);  // 50 Hz for 3 s, minus start-up
  // Steps 2 -> 3 -> 4 -> 2 ..., at least two full cycles in 3 s of a 0.8 s period.
  ASSERT_GE(phases.size(), 7u);
  const auto first = std::find(phases.begin(), phases.end(), 2);
  ASSERT_NE(first, phases.end());
  int cycles = 0;
  for (auto it = first; it + 1 != phases.end(); ++it) {
    const std::uint8_t next = *it == 2 ? 3 : *it == 3 ? 4 : 2;
    EXPECT_EQ(*(it + 1), next);
    cycles += *(it + 1) == 2 ? 1 : 0;
  }
  EXPECT_GE(cycles, 2);

  ASSERT_EQ(monitor.wait(std::chrono::seconds(10)).value_or(-1), 0) << monitor.stderr_text();
  const std::string out = monitor.stdout_text();
  ASSERT_GT(out.size(), 2u);
  const auto last_line = out.substr(out.rfind('\n', out.size() - 2) + 1);
  const auto j = nlohmann::json::parse(last_line);
  EXPECT_GT(j["topics"]["stability"]["count"].get<int>(), 50);
  EXPECT_GT(j["topics"]["joint_states"]["count"].get<int>(), 50);
  EXPECT_EQ(j["gait"]["controller"], "linear-small");
  EXPECT_TRUE(j["stability"]["statically_stable"].get<bool>());
}

TEST_F(Loop, InvalidCommandsAreRejectedWithReasons) {
  start_gateway();
  start_control();
  std::string err;
  EXPECT_EQ(cmd({"walk"}, &err), 1);  // relaxed: must stand first
  EXPECT_NE(err.find("stand first"), std::string::npos) << err;
  ASSERT_EQ(stand_when_ready(), 0);
  EXPECT_EQ(cmd({"walk", "--gait-period", "nan"}, &err), 1);
  EXPECT_NE(err.find("finite"), std::string::npos) << err;
  EXPECT_EQ(cmd({"walk", "--step-length", "0.5"}, &err), 1);
  EXPECT_NE(err.find("workspace"), std::string::npos) << err;
  EXPECT_EQ(cmd({"walk", "--step-height", "inf"}, &err), 1);
  EXPECT_EQ(cmd({"jump"}, &err), 64);  // not a command: usage error before anything is sent

  // Raw GaitCommands with values no tool would send.
  // A command without a verdict is a failure, whichever verdict was expected.
  auto verdict = [&](std::uint8_t command, std::uint8_t controller, std::uint32_t id) {
    const auto v = send_gait(command, controller, id);
    EXPECT_TRUE(v.has_value()) << "no verdict for command " << id;
    return v.value_or(std::make_pair(false, std::string("no verdict")));
  };
  const auto bad_command = verdict(9, 0, 101);
  EXPECT_FALSE(bad_command.first);
  EXPECT_NE(bad_command.second.find("unknown command 9"), std::string::npos) << bad_command.second;
  const auto bad_controller = verdict(1, 7, 102);
  EXPECT_FALSE(bad_controller.first);
  EXPECT_NE(bad_controller.second.find("unknown controller 7"), std::string::npos) << bad_controller.second;
  EXPECT_TRUE(verdict(1, 3, 103).first);  // and a good one still works
}

// A joint command with a goal beyond a joint's limit is refused whole by the real gateway: the
// robot does not move, and /diagnostics counts the refusal and names the joint.
TEST_F(Loop, AJointGoalBeyondItsLimitIsRefusedNotClampedIntoMotion) {
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  auto writer = ctx_->create_writer<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.writer);
  start_gateway();
  ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(10))) << gateway_->stderr_text();
  sensor_msgs::msg::JointState js;
  ASSERT_TRUE(wait_until([&] { return states.take_latest(js) && js.position().size() == kJoints; }, std::chrono::seconds(10)));
  const std::vector<double> start = js.position();
  const RobotModel& m = hexapod::test::robot();
  hexapod_msgs::msg::JointCommand cmd;
  cmd.position() = start;
  cmd.position()[4] = m.joint(4).upper + 0.3;  // the other 17 goals where the joints are
  std::string status;
  long invalid = 0;
  double moved = 0.0;
  const bool counted = wait_until(
      [&] {
        cmd.seq(cmd.seq() + 1);
        writer.write(cmd);
        if (states.take_latest(js) && js.position().size() == kJoints)
          for (std::size_t k = 0; k < kJoints; ++k) moved = std::max(moved, std::abs(js.position()[k] - start[k]));
        diagnostics.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& d) {
          for (const auto& st : d.status()) {
            if (st.name() != "hexapod/gateway") continue;
            for (const auto& kv : st.values()) {
              if (kv.key() == "invalid_commands") invalid = std::stol(kv.value());
              if (kv.key() == "last_invalid_command") status = kv.value();
            }
          }
        });
        return invalid >= 10;
      },
      std::chrono::seconds(10), std::chrono::milliseconds(20));
  ASSERT_TRUE(counted) << "invalid_commands " << invalid << "\n" << gateway_->stderr_text();
  EXPECT_NE(status.find("goal of " + m.joint(4).name), std::string::npos) << status;
  EXPECT_NE(status.find("outside its limits"), std::string::npos) << status;
  EXPECT_LT(moved, 1e-6) << "a joint moved on refused commands";
}

TEST_F(Loop, KilledGatewayIsReportedWithinTwoDeadlinesAndARestartRecovers) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  auto stability = ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kState.reader);
  start_gateway();
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background"}), 0);
  {  // The kill lands on a walk: the control computes stability from the gateway's joint states.
    hexapod_msgs::msg::StabilityState walking;
    ASSERT_TRUE(wait_until([&] { return stability.take_latest(walking) && walking.phase() >= 2 && walking.phase() <= 4; },
                           std::chrono::seconds(10)))
        << "the control never walked on the gateway's joint states";
  }
  hexapod_msgs::msg::GaitState g;
  while (gait.take_latest(g)) {
  }
  gateway_->signal(SIGKILL);
  const auto killed = Clock::now();
  bool fault = false;
  while (!fault && Clock::now() - killed < std::chrono::seconds(3)) {
    while (gait.take_latest(g)) fault = fault || g.fault();
    std::this_thread::sleep_for(milliseconds(1));
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - killed).count();
  ASSERT_TRUE(fault);
  EXPECT_NE(g.fault_reason().find("joint states"), std::string::npos) << g.fault_reason();
  EXPECT_EQ(g.phase(), 5);  // hold
  // The sensor reader requests a 60 ms deadline (3 periods of 20 ms): two of them.
  EXPECT_LT(ms, 120.0);
  RecordProperty("fault_after_kill_ms", std::to_string(ms));

  // Data back (once the new gateway is discovered, which can take a while under load): the gait
  // still holds until a new command.
  const auto restarted_ns = dds::to_nanoseconds(dds::ros_now());
  start_gateway();
  hexapod_msgs::msg::StabilityState s;
  bool fresh = false;
  for (const auto until = Clock::now() + std::chrono::seconds(10); !fresh && Clock::now() < until;) {
    while (stability.take_latest(s)) fresh = dds::to_nanoseconds(s.header().stamp()) > restarted_ns;
    std::this_thread::sleep_for(milliseconds(5));
  }
  ASSERT_TRUE(fresh) << "no stability computed from the restarted gateway's joint states";
  hold_for(milliseconds(300));  // fixed: the gait must NOT resume by itself within it
  ASSERT_TRUE(stability.take_latest(s));
  EXPECT_EQ(s.phase(), 5);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background"}), 0);
  ASSERT_TRUE(wait_until([&] { return stability.take_latest(s) && s.phase() >= 2 && s.phase() <= 4; }, std::chrono::seconds(10)))
      << "no walking stability within 10 s of the new walk command (phase " << int{s.phase()} << ")";
  EXPECT_GE(s.phase(), 2);
  EXPECT_LE(s.phase(), 4);
  while (gait.take_latest(g)) {
  }
  EXPECT_FALSE(g.fault());
}

TEST_F(Loop, KilledControlSendsTheGatewayToItsSafeStateAndARestartRecovers) {
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto diag = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  start_gateway();
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background", "--gait-period", "0.8"}), 0);
  const RobotModel model = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  JointVector stand{};
  standing_pose(model, stand);
  sensor_msgs::msg::JointState js;
  auto distance_from_stand = [&] {
    double d = 0.0;
    for (std::size_t k = 0; k < kJoints; ++k) d = std::max(d, std::abs(js.position()[k] - stand[k]));
    return d;
  };
  // Kill mid-stride, with the legs well away from the standing pose (at the start of each step 2
  // the feet pass through it).
  double away = 0.0;
  const auto give_up = Clock::now() + std::chrono::seconds(5);
  while (away < 0.05 && Clock::now() < give_up) {
    if (states.take_latest(js) && js.position().size() == kJoints) away = distance_from_stand();
    std::this_thread::sleep_for(milliseconds(2));
  }
  ASSERT_GE(away, 0.05);
  control_->signal(SIGKILL);
  const auto killed = Clock::now();
  double error = 1.0;
  // safe_timeout 0.5 s, then a rate-limited move to the standing pose.
  while (error > 1e-3 && Clock::now() - killed < std::chrono::milliseconds(2500)) {
    if (states.take_latest(js) && js.position().size() == kJoints) error = distance_from_stand();
    std::this_thread::sleep_for(milliseconds(5));
  }
  const double reached_ms = std::chrono::duration<double, std::milli>(Clock::now() - killed).count();
  EXPECT_LE(error, 1e-3);
  EXPECT_GT(reached_ms, 450.0);  // it held first: the safe state only after safe_timeout
  RecordProperty("safe_pose_after_kill_ms", std::to_string(reached_ms));
  std::string gateway_message;
  const auto end = Clock::now() + std::chrono::seconds(3);
  while (gateway_message.find("safe") == std::string::npos && Clock::now() < end) {
    diag.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& a) {
      for (const auto& st : a.status())
        if (st.name() == "hexapod/gateway") gateway_message = st.message();
    });
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_NE(gateway_message.find("joint commands: safe"), std::string::npos) << gateway_message;

  start_control();  // a new control service takes over (gait state starts relaxed: stand again)
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background", "--gait-period", "0.8"}), 0);
  double moved = 0.0;
  ASSERT_TRUE(wait_until(
      [&] {
        if (!states.take_latest(js) || js.position().size() != kJoints) return false;
        moved = 0.0;
        for (std::size_t k = 0; k < kJoints; ++k) moved = std::max(moved, std::abs(js.position()[k] - stand[k]));
        return moved > 0.01;
      },
      std::chrono::seconds(10)))
      << "the legs did not leave the standing pose within 10 s of the new walk command";
  EXPECT_GT(moved, 0.01);  // walking again: the legs left the standing pose
}

}  // namespace
}  // namespace hexapod::system_test
