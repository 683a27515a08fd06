// Every service ends on SIGTERM within its stated bound in every state (docs/topics-and-qos.md, "Deadlines and
// faults"): the gateway within 2 s (its safe pose takes at most 1 s), control, monitor and
// hexapod_cmd within 1 s, hexapod_experiment within 3 s; each exits with its own code, not killed
// by the signal.
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "robot_fixture.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using hexapod::test::wait_until;

constexpr double kGatewayBoundS = 2.0, kOtherBoundS = 1.0;

class Sigterm : public RobotFixture {
 protected:
  // SIGTERM to c; seconds until it exited (the test fails past bound, and the child is killed).
  double stop(Child& c, double bound, int expect_rc = 0, const char* what = "") {
    const auto t0 = Clock::now();
    c.signal(SIGTERM);
    const auto rc = c.wait(std::chrono::milliseconds(static_cast<int>(1e3 * bound) + 5000));
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_TRUE(rc.has_value()) << what << ": still running 5 s past its bound\n" << c.stderr_text();
    EXPECT_EQ(rc.value_or(-1), expect_rc) << what << "\n" << c.stderr_text();
    EXPECT_LT(s, bound) << what << "\n" << c.stderr_text();
    RecordProperty(std::string("stop_s_") + what, std::to_string(s));
    std::printf("%s: stopped %.0f ms after SIGTERM\n", what, 1e3 * s);
    return s;
  }
  // Stand and walk, and wait until the control's stability says it walks.
  void walk() {
    ASSERT_EQ(stand_when_ready(), 0);
    ASSERT_EQ(cmd({"walk", "--background", "--for", "3600"}), 0);
    ASSERT_TRUE(wait_walking());
  }
  // True once the control's newest GaitState reports a fault (its sensor-fault hold), within 10 s.
  static bool wait_for_fault(dds::Reader<hexapod_msgs::msg::GaitState>& gait) {
    hexapod_msgs::msg::GaitState g;
    return wait_until(
        [&] {
          gait.take_latest(g);
          return g.fault();
        },
        std::chrono::seconds(10));
  }
};

TEST_F(Sigterm, GatewayWaitingForItsFirstCommand) {
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  start_gateway();
  sensor_msgs::msg::JointState js;
  ASSERT_TRUE(wait_until([&] { return states.take_latest(js); }, std::chrono::seconds(10)))
      << "the gateway published no joint state within 10 s (its loop never ran)\n" << gateway_->stderr_text();
  stop(*gateway_, kGatewayBoundS, 0, "gateway waiting");
}

TEST_F(Sigterm, GatewayWalkingThenControlInItsSensorFaultHold) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  start_gateway();
  start_control();
  walk();
  stop(*gateway_, kGatewayBoundS, 0, "gateway walking");
  ASSERT_TRUE(wait_for_fault(gait)) << "control: no fault hold within 10 s of its gateway's exit\n"
                                    << control_->stderr_text();  // joint states missing, stance held
  stop(*control_, kOtherBoundS, 0, "control in fault hold");
}

TEST_F(Sigterm, GatewayInItsSafeStateWithTheControlFrozen) {
  start_gateway();
  start_control();
  walk();
  control_->signal(SIGSTOP);  // matched but silent: hold, then the safe state after 0.5 s
  // A fixed time on purpose: 0.3 s into the safe move. The mode change reaches /diagnostics only
  // within its 1 s period, so waiting on that would send SIGTERM at another point of the move.
  std::this_thread::sleep_for(milliseconds(800));
  stop(*gateway_, kGatewayBoundS, 0, "gateway safe, control frozen");
  control_->signal(SIGCONT);
  stop(*control_, kOtherBoundS, 0, "control after its gateway left");
}

TEST_F(Sigterm, ControlWithItsGatewayFrozen) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  start_gateway();
  start_control();
  walk();
  gateway_->signal(SIGSTOP);
  ASSERT_TRUE(wait_for_fault(gait)) << "control: no fault hold within 10 s of its gateway freezing\n"
                                    << control_->stderr_text();  // it noticed the frozen gateway
  stop(*control_, kOtherBoundS, 0, "control, gateway frozen");
  gateway_->signal(SIGCONT);
  stop(*gateway_, kGatewayBoundS, 0, "gateway after its control left");
}

TEST_F(Sigterm, LockstepGatewayWaitingForAnAnswerAndLockstepControl) {
  start_gateway({"--lockstep", "--wait-subscribers", "1"});
  start_control({"--lockstep"});
  walk();
  control_->signal(SIGSTOP);  // the gateway waits for the answer, sending the state again
  // Not observed (the resends are best effort and counted only in the gateway's summary): 300 ms
  // is three of its 0.1 s resend periods.
  std::this_thread::sleep_for(milliseconds(300));
  stop(*gateway_, kGatewayBoundS, 0, "lockstep gateway waiting");
  control_->signal(SIGCONT);
  stop(*control_, kOtherBoundS, 0, "lockstep control");
}

TEST_F(Sigterm, ControlWithoutAGateway) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  start_control();
  hexapod_msgs::msg::GaitState g;
  ASSERT_TRUE(wait_until([&] { return gait.take_latest(g); }, std::chrono::seconds(10)))
      << "the control published no GaitState within 10 s (its loop never ran)\n" << control_->stderr_text();
  stop(*control_, kOtherBoundS, 0, "control alone");
}

TEST_F(Sigterm, MonitorAndACommandWaitingForAControlService) {
  Child monitor({bin("hexapod_monitor"), "--profile", profile_, "--json"}, dds::test::temp_path("monitor.err"),
                dds::test::temp_path("monitor.out"));
  auto argv = common_args("hexapod_cmd");
  argv.insert(argv.begin() + 1, {"stand", "--timeout", "30"});
  Child waiting(argv, dds::test::temp_path("cmd.err"), dds::test::temp_path("cmd.out"));
  // Start-up of both, not observed: a reader or writer of the test's own would be the control
  // service hexapod_cmd waits for (and the one the monitor counts).
  std::this_thread::sleep_for(milliseconds(800));
  stop(monitor, kOtherBoundS, 0, "monitor");
  stop(waiting, kOtherBoundS, 130, "hexapod_cmd waiting");  // interrupted: 130, participant deleted
}

// The experiment runner mid-run: its gateway and control get SIGTERM in turn (each within its
// bound), then it exits 130. Bound: the two services' plus its own teardown.
TEST_F(Sigterm, ExperimentRunnerMidRun) {
  const std::string out = dds::test::temp_path("experiment");
  Child runner({bin("hexapod_experiment"), "--out", out, "--no-render", "--no-plots", "--engine", "dds", "--slopes", "26",
                "--controllers", "fuzzy", "--duration", "600", "--domain", std::to_string(domain_)},
               dds::test::temp_path("experiment.err"), dds::test::temp_path("experiment.out"));
  // Discovery done, walking in lockstep. Not observed: the runner starts its services itself and
  // reports nothing before its run ends; a reader of the test's would join the run on its domain.
  std::this_thread::sleep_for(milliseconds(2500));
  stop(runner, kGatewayBoundS + kOtherBoundS, 130, "hexapod_experiment");
  std::system(("rm -rf '" + out + "'").c_str());
}

}  // namespace
}  // namespace hexapod::system_test
