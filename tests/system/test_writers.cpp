// One gateway per robot, and who commanded: a second gateway started beside the robot's on the
// same namespace makes the control hold and say so, until it is gone; the control's and the
// gateway's logs name the participant that sent each accepted command.
#include <signal.h>

#include <sstream>

#include "robot_fixture.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using hexapod::test::wait_until;
using std::chrono::seconds;

class Writers : public RobotFixture {
 protected:
  // The services at info level: the "who commanded" lines are info.
  std::unique_ptr<Child> start(const char* exe, std::vector<std::string> extra, const char* err) {
    std::vector<std::string> args{bin(exe), "--profile", profile_, "--log-level", "info"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(args, dds::test::temp_path(err));
  }
  std::unique_ptr<Child> start_gateway_at_info(const char* err = "gateway.err") {
    return start("hexapod_gateway", {"--backend", "loopback", "--safe-timeout", safe_timeout_}, err);
  }

  // The control's own status on /diagnostics, the newest one seen: (level, message).
  bool control_status(dds::Reader<diagnostic_msgs::msg::DiagnosticArray>& diag, std::uint8_t& level, std::string& message) {
    bool seen = false;
    diag.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& a) {
      for (const auto& st : a.status())
        if (st.name() == "control" || (st.name().size() > 8 && st.name().compare(st.name().size() - 8, 8, "/control") == 0)) {
          level = st.level();
          message = st.message();
          seen = true;
        }
    });
    return seen;
  }

  static std::string prefix_of(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream s;
    s << guid.guidPrefix;
    return s.str();
  }
};

TEST_F(Writers, ASecondGatewayOnTheNamespaceHoldsTheControlNamingBothUntilItIsGone) {
  auto diag = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  gateway_ = start_gateway_at_info();
  start_control();
  const auto stand = send_gait(hexapod_msgs::msg::GaitCommand_Constants::STAND, 0, 1, 1.6, seconds(20));
  ASSERT_TRUE(stand && stand->first) << (stand ? stand->second : "no verdict") << control_->stderr_text();

  auto second = start_gateway_at_info("gateway2.err");
  hexapod_msgs::msg::GaitState g;
  std::uint8_t level = 0;
  std::string message;
  // The fault: the GaitState holds and names the second gateway; /diagnostics is ERROR naming both.
  ASSERT_TRUE(wait_until([&] {
    while (gait.take_latest(g)) {
    }
    return g.fault() && g.fault_reason().find("second gateway") != std::string::npos &&
           g.phase() == hexapod_msgs::msg::GaitState_Constants::PHASE_HOLD;
  }, seconds(15))) << "fault: " << g.fault() << " '" << g.fault_reason() << "'\n" << control_->stderr_text();
  EXPECT_NE(g.fault_reason().find("2 joint_states writers"), std::string::npos) << g.fault_reason();
  ASSERT_TRUE(wait_until([&] {
    control_status(diag, level, message);
    return level == diagnostic_msgs::msg::DiagnosticStatus_Constants::ERROR;
  }, seconds(5))) << message;
  // Both gateways' participants by GUID prefix (their names say "pid <n>").
  EXPECT_NE(message.find("pid " + std::to_string(gateway_->pid())), std::string::npos) << message;
  EXPECT_NE(message.find("pid " + std::to_string(second->pid())), std::string::npos) << message;
  const auto refused = send_gait(hexapod_msgs::msg::GaitCommand_Constants::STAND, 0, 2);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->first);
  EXPECT_NE(refused->second.find("hardware fault: a second gateway"), std::string::npos) << refused->second;

  // The second one gone: the control is fed by one gateway again and obeys a new command.
  second->signal(SIGKILL);
  ASSERT_TRUE(wait_until([&] {
    control_status(diag, level, message);
    return level == diagnostic_msgs::msg::DiagnosticStatus_Constants::OK;
  }, seconds(10))) << message;
  const auto again = send_gait(hexapod_msgs::msg::GaitCommand_Constants::STAND, 0, 3);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->first) << again->second;
  EXPECT_TRUE(control_->running());
}

TEST_F(Writers, ARestartedGatewayIsNotASecondOne) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  gateway_ = start_gateway_at_info();
  start_control();
  const auto stand = send_gait(hexapod_msgs::msg::GaitCommand_Constants::STAND, 0, 1, 1.6, seconds(20));
  ASSERT_TRUE(stand && stand->first);
  gateway_->signal(SIGKILL);  // its writers stay matched for the lease: only samples tell
  gateway_->wait(seconds(5));
  gateway_ = start_gateway_at_info("gateway_restarted.err");
  sensor_msgs::msg::JointState js;
  ASSERT_TRUE(wait_until([&] { return states.take_latest(js); }, seconds(15)));
  // Samples from the new gateway for twice the conflict window: no second-gateway fault.
  hexapod_msgs::msg::GaitState g;
  const auto end = Clock::now() + seconds(2);
  while (Clock::now() < end) {
    while (gait.take_latest(g))
      ASSERT_EQ(g.fault_reason().find("second gateway"), std::string::npos) << g.fault_reason();
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_EQ(control_->stderr_text().find("second gateway"), std::string::npos) << control_->stderr_text();
}

TEST_F(Writers, TheLogsNameTheParticipantThatCommanded) {
  gateway_ = start_gateway_at_info();
  control_ = start("hexapod_control", {}, "control.err");
  const auto stand = send_gait(hexapod_msgs::msg::GaitCommand_Constants::STAND, 0, 7, 1.6, seconds(20));
  ASSERT_TRUE(stand && stand->first) << (stand ? stand->second : "no verdict");
  const std::string me = prefix_of(ctx_->participant()->guid());
  ASSERT_TRUE(wait_until([&] { return control_->stderr_text().find("command 7 (stand) accepted from " + me) != std::string::npos; },
                         seconds(5)))
      << "wanted the sender's GUID prefix " << me << " in:\n" << control_->stderr_text();

  // A cmd_vel Twist starts a walk lease: logged once with its sender, renewals are not.
  auto twist = ctx_->create_writer<geometry_msgs::msg::Twist>(topics::kCmdVel, profiles::kLatchedWriter);
  ASSERT_TRUE(twist.wait_for_readers(1, seconds(10)));
  geometry_msgs::msg::Twist t;
  t.linear().x(0.02);
  const std::string lease = "cmd_vel walk lease started from " + me;
  ASSERT_TRUE(wait_until([&] {
    twist.write(t);
    return control_->stderr_text().find(lease) != std::string::npos;
  }, seconds(10), milliseconds(50))) << control_->stderr_text();

  // The gateway names the writer its joint commands come from: the control's participant.
  const std::string log = gateway_->stderr_text();
  EXPECT_NE(log.find("joint commands from "), std::string::npos) << log;
  EXPECT_NE(log.find("pid " + std::to_string(control_->pid()) + "'"), std::string::npos) << log;
}

}  // namespace
}  // namespace hexapod::system_test
