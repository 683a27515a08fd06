// A control service restarted under a standing robot (the gateway at --at-start relax, torque
// following the gait): the new control starts relaxed, and that must not drop the robot. Measured
// on the MuJoCo robot: the joints stay where the first control stood them until the new one
// stands, and /diagnostics says why the gateway holds.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include "robot_fixture.hpp"
#include "settle.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using hexapod::test::hold_for;
using hexapod::test::wait_until;

class ControlRestart : public RobotFixture {
 protected:
  // The newest joint positions within `wait`.
  std::vector<double> positions(dds::Reader<sensor_msgs::msg::JointState>& r, milliseconds wait = milliseconds(300)) {
    sensor_msgs::msg::JointState js;
    std::vector<double> q;
    for (const auto end = Clock::now() + wait; Clock::now() < end;) {
      while (r.take_latest(js)) q = js.position();
      std::this_thread::sleep_for(milliseconds(5));
    }
    return q;
  }
  static double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
    return a.size() == b.size() && !a.empty() ? d : INFINITY;
  }
};

TEST_F(ControlRestart, ANewControlStartingRelaxedDoesNotDropAStandingRobot) {
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto diag = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  gateway_ = std::make_unique<Child>(std::vector<std::string>{bin("hexapod_gateway"), "--profile", profile_, "--log-level", "warn",
                                                              "--backend", "sim", "--at-start", "relax"},
                                     dds::test::temp_path("gateway.err"));
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  // Risen to the standing pose and settled (joints still within one encoder count for 0.5 s):
  // the reference pose is taken here.
  ASSERT_TRUE(hexapod::test::wait_until_joints_still<sensor_msgs::msg::JointState>(states, 0.006, milliseconds(500),
                                                                                   std::chrono::seconds(15)));
  const auto standing = positions(states);
  ASSERT_EQ(standing.size(), 18u);

  control_->signal(SIGKILL);
  control_->wait(std::chrono::seconds(5));
  start_control();  // relaxed, commanding the standing pose with its gait in RELAX
  hold_for(milliseconds(3000));  // fixed: for 3 s the robot must NOT move (checked below)
  const auto after = positions(states);
  // Torque off would let the body fall onto its belly: femurs and tibias move by tenths of a rad.
  EXPECT_LT(max_diff(standing, after), 0.02) << "the robot moved when the control restarted";
  bool said = false;
  for (const auto end = Clock::now() + std::chrono::seconds(3); !said && Clock::now() < end;) {
    diag.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& arr) {
      for (const auto& st : arr.status()) said = said || st.message().find("new control service relaxed") != std::string::npos;
    });
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_TRUE(said) << "no /diagnostics status said why the gateway holds";
  // The new control stands: followed again; RELAX then turns torque off (the body settles).
  ASSERT_EQ(stand_when_ready(), 0);
  hold_for(milliseconds(1000));  // fixed: the new control takes over and the robot must NOT drop meanwhile
  EXPECT_LT(max_diff(standing, positions(states)), 0.05);
  ASSERT_EQ(cmd({"relax"}), 0);
  std::vector<double> relaxed;
  ASSERT_TRUE(wait_until(
      [&] {
        relaxed = positions(states);
        return relaxed.size() == standing.size() && max_diff(standing, relaxed) > 0.05;
      },
      std::chrono::seconds(10)))
      << "RELAX did not turn torque off: the body did not settle away from the standing pose within 10 s";
  EXPECT_GT(max_diff(standing, relaxed), 0.05) << "RELAX did not turn torque off";
}

}  // namespace
}  // namespace hexapod::system_test
