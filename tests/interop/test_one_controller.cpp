// One controller per robot: a second joint-command writer on a robot's
// namespace, while its control service runs, makes the gateway hold (goals unchanged) with a
// /diagnostics ERROR naming both writers (GUIDs and participant names); the fault clears when only
// one writer remains, and the robot walks again on a new command. Real processes: the gateway
// (loopback) and hexapod_control, and as the second writer either the test's own participant or a
// second hexapod_control.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/profiles.hpp"
#include "robot_processes.hpp"

namespace hexapod::interop_test {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;
constexpr const char* kProfile = "hexapod_participant_loopback_many";
constexpr const char* kNs = "r1";

int run_cmd(std::vector<std::string> args) {
  RobotOptions o;
  o.ros_namespace = kNs;
  o.profile = kProfile;
  auto argv = service_args("hexapod_cmd", o);
  argv.insert(argv.begin() + 1, args.begin(), args.end());
  Child c(argv, dds::test::temp_path("one_controller_cmd.err"));
  return c.wait(std::chrono::seconds(30)).value_or(-1);
}

dds::ContextOptions test_context(const std::string& name) {
  dds::ContextOptions co;
  co.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  co.participant_profile = kProfile;
  co.ros_namespace = kNs;
  co.participant_name = name;
  return co;
}

// What the test sees of the robot: joint states and the gateway's own /diagnostics status.
struct View {
  explicit View(dds::Context& ctx)
      : states(ctx.create_reader<sensor_msgs::msg::JointState>(dds::topics::kJointStates, profiles::kSensorStream.reader)),
        diag(ctx.create_reader<diagnostic_msgs::msg::DiagnosticArray>(dds::topics::kDiagnostics, profiles::kDiagnostics.reader)) {}
  void poll() {
    sensor_msgs::msg::JointState s;
    if (states.take_latest(s) && s.position().size() == ref.size())
      for (std::size_t k = 0; k < ref.size(); ++k) motion = std::max(motion, std::abs(s.position()[k] - ref[k]));
    if (s.position().size() == kJoints) last_position = s.position();
    arrays.clear();
    diag.take_all(arrays);
    for (const auto& a : arrays)
      for (const auto& st : a.data.status())
        if (st.name() == "r1/gateway") {
          level = st.level();
          message = st.message();
          if (level == 2) error_message = message;
        }
  }
  // Polls for `d`, or until done() (checked after each poll).
  template <class Done>
  void poll_for(std::chrono::milliseconds d, Done done) {
    for (auto end = Clock::now() + d; Clock::now() < end;) {
      poll();
      if (done()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  dds::Reader<sensor_msgs::msg::JointState> states;
  dds::Reader<diagnostic_msgs::msg::DiagnosticArray> diag;
  std::vector<dds::Sample<diagnostic_msgs::msg::DiagnosticArray>> arrays;
  std::vector<double> ref, last_position;  // motion: largest change of a joint from ref since set
  double motion = 0.0;
  int level = -1;
  std::string message, error_message;
};

class OneController : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    RobotOptions o;
    o.ros_namespace = kNs;
    o.profile = kProfile;
    robot_ = std::make_unique<RobotProcesses>(o);
    ctx_ = std::make_unique<dds::Context>(test_context("test observer"));
    view_ = std::make_unique<View>(*ctx_);
    ASSERT_EQ(run_cmd({"stand"}), 0) << robot_->logs();
    view_->poll_for(std::chrono::milliseconds(1500), [] { return false; });  // settles in its stance
    ASSERT_EQ(view_->last_position.size(), kJoints);
    ASSERT_LT(view_->level, 2) << view_->message;
  }
  // After the second writer left: the ERROR clears, and the robot walks again on a new command.
  void expect_recovery() {
    View& v = *view_;
    v.poll_for(std::chrono::seconds(5), [&] { return v.level >= 0 && v.level < 2; });
    EXPECT_LT(v.level, 2) << v.message;
    EXPECT_EQ(v.message.find("second joint-command writer"), std::string::npos) << v.message;
    ASSERT_EQ(run_cmd({"walk", "--for", "600", "--background", "--gait-period", "0.8"}), 0) << robot_->logs();
    v.ref = v.last_position;
    v.motion = 0.0;
    v.poll_for(std::chrono::seconds(3), [&] { return v.motion > 0.05; });
    EXPECT_GT(v.motion, 0.05) << "the gateway did not follow its control again";
    EXPECT_TRUE(robot_->running()) << robot_->logs();
  }
  std::unique_ptr<RobotProcesses> robot_;
  std::unique_ptr<dds::Context> ctx_;
  std::unique_ptr<View> view_;
};

TEST_F(OneController, AJointCommandWriterBesideTheControlHoldsTheGatewayNamingBothUntilItLeaves) {
  View& v = *view_;
  auto intruder = std::make_unique<dds::Context>(test_context("intruder"));
  auto writer = intruder->create_writer<hexapod_msgs::msg::JointCommand>(dds::topics::kJointCommands, profiles::kCommandStream.writer);
  ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(10)));
  hexapod_msgs::msg::JointCommand cmd;
  cmd.position() = v.last_position;
  for (auto& q : cmd.position()) q += 0.2;  // a pose the gateway must not go to
  v.ref = v.last_position;
  v.motion = 0.0;
  for (auto end = Clock::now() + std::chrono::seconds(3); Clock::now() < end;) {
    cmd.seq(cmd.seq() + 1);
    writer.write(cmd);
    v.poll_for(std::chrono::milliseconds(20), [] { return false; });
  }
  EXPECT_LT(v.motion, 1e-3) << "the gateway followed a command while two writers commanded";
  EXPECT_EQ(v.level, 2) << v.message;
  const std::string& e = v.error_message;
  std::printf("gateway status: %s\n", e.c_str());
  EXPECT_NE(e.find("second joint-command writer, holding the last safe goal: 2 joint-command writers: "), std::string::npos) << e;
  EXPECT_NE(e.find("(participant 'intruder')"), std::string::npos) << e;
  EXPECT_NE(e.find("(participant 'r1/control pid "), std::string::npos) << e;
  EXPECT_NE(e.find("|0.0."), std::string::npos) << e;  // GUIDs: prefix|entity id
  intruder.reset();  // the writer leaves
  expect_recovery();
}

TEST_F(OneController, ASecondControlServiceOnTheSameNamespaceHoldsTheGatewayUntilItStops) {
  View& v = *view_;
  RobotOptions o;
  o.ros_namespace = kNs;
  o.profile = kProfile;
  auto second = std::make_unique<Child>(service_args("hexapod_control", o), dds::test::temp_path("second_control.err"));
  v.poll_for(std::chrono::seconds(10), [&] { return v.level == 2; });
  ASSERT_EQ(v.level, 2) << v.message;
  const std::string& e = v.error_message;
  const std::size_t first = e.find("(participant 'r1/control pid ");
  ASSERT_NE(first, std::string::npos) << e;
  EXPECT_NE(e.find("(participant 'r1/control pid ", first + 1), std::string::npos) << e;  // both named
  // Holding: a walk is refused by the control services, and the joints stay.
  v.ref = v.last_position;
  v.motion = 0.0;
  EXPECT_NE(run_cmd({"walk", "--gait-period", "0.8"}), 0);
  v.poll_for(std::chrono::seconds(1), [] { return false; });
  EXPECT_LT(v.motion, 1e-3);
  second->signal(SIGTERM);
  ASSERT_EQ(second->wait(std::chrono::seconds(10)).value_or(-1), 0) << second->stderr_text();
  expect_recovery();
}

}  // namespace
}  // namespace hexapod::interop_test
