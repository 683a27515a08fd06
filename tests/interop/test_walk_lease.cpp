// Walk leases: a WALK lasts GaitCommand.lease_duration (hexapod_cmd walk --for
// S) unless another WALK renews it; an expired walk stops at the gait's next safe phase, as STOP
// does. Real processes: gateway (loopback) and hexapod_control; hexapod_cmd, and the test's own
// participant renewing as hexapod_monitor --teleop does.
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/profiles.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "robot_processes.hpp"

namespace hexapod::interop_test {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;
constexpr const char* kProfile = "hexapod_participant_loopback_many";
constexpr const char* kNs = "lease";
constexpr double kGaitPeriod = 0.8;  // s: an expired walk stands again within one cycle
constexpr std::uint8_t kStand = 1;   // GaitState.phase: step 1 (all feet down)
// Slack on top of lease + one gait cycle: GaitState delivery and a loaded machine's scheduling.
constexpr double kSlack = 0.5;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class WalkLease : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    RobotOptions o;
    o.ros_namespace = kNs;
    o.profile = kProfile;
    robot_ = std::make_unique<RobotProcesses>(o);
    dds::ContextOptions co;
    co.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
    co.participant_profile = kProfile;
    co.ros_namespace = kNs;
    co.participant_name = "walk lease test";
    ctx_ = std::make_unique<dds::Context>(co);
    gait_ = std::make_unique<dds::Reader<hexapod_msgs::msg::GaitState>>(
        ctx_->create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, profiles::kState.reader));
    ASSERT_EQ(cmd({"stand"}), 0) << robot_->logs();
  }
  int cmd(std::vector<std::string> args) {
    RobotOptions o;
    o.ros_namespace = kNs;
    o.profile = kProfile;
    auto argv = service_args("hexapod_cmd", o);
    argv.insert(argv.begin() + 1, args.begin(), args.end());
    Child c(argv, dds::test::temp_path("lease_cmd.err"));
    return c.wait(std::chrono::seconds(30)).value_or(-1);
  }
  // Polls GaitState for up to `d`; phase is the latest; walked is set once a step 2-4 was seen;
  // stood_at is when the phase went back to step 1 after walking (s since t0), or -1.
  void watch(double d, Clock::time_point t0) {
    const auto end = Clock::now() + std::chrono::duration<double>(d);
    hexapod_msgs::msg::GaitState g;
    while (Clock::now() < end) {
      while (gait_->take_latest(g)) {
        phase = g.phase();
        last = g;
        if (phase >= 2 && phase <= 4) walked = true;
        if (walked && phase == kStand && stood_at < 0.0) stood_at = since(t0);
        if (stood_at >= 0.0 && phase != kStand) walked_again = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  std::unique_ptr<RobotProcesses> robot_;
  std::unique_ptr<dds::Context> ctx_;
  std::unique_ptr<dds::Reader<hexapod_msgs::msg::GaitState>> gait_;
  hexapod_msgs::msg::GaitState last;
  int phase = -1;
  bool walked = false, walked_again = false;
  double stood_at = -1.0;
};

TEST_F(WalkLease, AWalkForTwoSecondsStopsByItselfAtTheNextSafePhase) {
  ASSERT_EQ(cmd({"walk", "--for", "2", "--gait-period", "0.8"}), 0) << robot_->logs();
  const auto accepted = Clock::now();  // the lease began a GaitState round trip before
  watch(2.0 + kGaitPeriod + kSlack + 1.0, accepted);  // 1 s more: it stays standing
  EXPECT_TRUE(walked);
  ASSERT_GE(stood_at, 0.0) << "still walking " << 2.0 + kGaitPeriod + kSlack + 1.0 << " s after a walk --for 2";
  EXPECT_GE(stood_at, 2.0 - 0.2) << "stopped before its lease ran out";
  EXPECT_LE(stood_at, 2.0 + kGaitPeriod + kSlack);
  EXPECT_FALSE(walked_again);
  EXPECT_EQ(phase, kStand);
  EXPECT_FALSE(last.fault()) << last.fault_reason();
  EXPECT_TRUE(robot_->running()) << robot_->logs();
}

TEST_F(WalkLease, RenewedWalksKeepWalkingAndTheLastOneStopsWhenItsLeaseRunsOut) {
  auto writer = ctx_->create_writer<hexapod_msgs::msg::GaitCommand>(dds::topics::kGaitCommand, profiles::kGaitCommand.writer);
  ASSERT_TRUE(writer.wait_for_readers(1, std::chrono::seconds(10)));
  hexapod_msgs::msg::GaitCommand c;
  c.command(1);  // WALK
  c.step_length(0.04);
  c.step_height(0.03);
  c.period(kGaitPeriod);
  c.controller(0);
  // An out-of-range lease is refused with its reason.
  c.command_id(11);
  c.lease_duration(-1.0);
  writer.write(c);
  hexapod_msgs::msg::GaitState g;
  for (auto end = Clock::now() + std::chrono::seconds(3); Clock::now() < end && last.last_command_id() != 11;) {
    while (gait_->take_latest(g)) last = g;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(last.last_command_id(), 11u);
  EXPECT_FALSE(last.last_command_accepted());
  EXPECT_NE(last.reason().find("lease_duration"), std::string::npos) << last.reason();

  // As hexapod_monitor --teleop: 1 s leases renewed every 0.3 s, for 4 s (four leases' worth).
  const auto start = Clock::now();
  for (std::uint32_t id = 12; since(start) < 4.0; ++id) {
    c.header().stamp(dds::ros_now());
    c.command_id(id);
    c.lease_duration(1.0);
    writer.write(c);
    watch(0.3, start);
  }
  EXPECT_TRUE(walked);
  EXPECT_LT(stood_at, 0.0) << "stood at " << stood_at << " s although renewed every 0.3 s";
  const auto last_renewal = Clock::now();
  stood_at = -1.0;
  watch(1.0 + kGaitPeriod + kSlack + 0.5, last_renewal);
  ASSERT_GE(stood_at, 0.0) << "still walking after the last 1 s lease";
  EXPECT_GE(stood_at, 1.0 - 0.3);
  EXPECT_LE(stood_at, 1.0 + kGaitPeriod + kSlack);
  EXPECT_EQ(phase, kStand);
  EXPECT_TRUE(robot_->running()) << robot_->logs();
}

// hexapod_monitor --teleop on a pseudo-terminal (its keys come from a terminal), killed with
// SIGKILL on destruction unless it ended.
class TeleopMonitor {
 public:
  explicit TeleopMonitor(std::vector<std::string> argv) {
    pid_ = forkpty(&master_, nullptr, nullptr, nullptr);
    if (pid_ == 0) {
      std::vector<char*> a;
      for (auto& s : argv) a.push_back(s.data());
      a.push_back(nullptr);
      execv(a[0], a.data());
      _exit(127);
    }
  }
  ~TeleopMonitor() {
    kill_now();
    if (master_ >= 0) close(master_);
  }
  bool started() const { return pid_ > 0 && master_ >= 0; }
  void key(char c) { (void)!write(master_, &c, 1); }
  // Reads what the monitor printed (a full pty would block it).
  void drain() {
    char buf[4096];
    pollfd p{master_, POLLIN, 0};
    while (poll(&p, 1, 0) > 0 && (p.revents & POLLIN) != 0 && read(master_, buf, sizeof buf) > 0) {}
  }
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  int master_ = -1;
};

// The monitor's teleop walks on 1 s leases it renews every 0.3 s: the robot walks for as long as
// the monitor runs (here 4 s, four leases' worth, after a single `w`), and a monitor killed with
// SIGKILL (no STOP sent) stops the robot within its last lease and one gait cycle.
TEST_F(WalkLease, TeleopRenewsItsWalkWhileTheMonitorRunsAndAKilledMonitorStopsTheRobot) {
  RobotOptions o;
  o.ros_namespace = kNs;
  o.profile = kProfile;
  auto argv = service_args("hexapod_monitor", o);
  argv.insert(argv.end(), {"--teleop", "--refresh", "0.5"});
  TeleopMonitor monitor(argv);
  ASSERT_TRUE(monitor.started());
  // Discovery: the monitor's gait command writer must match the control's reader before `w`.
  // A fixed 2 s: the match is between two other processes, and the test drains the monitor's
  // screen without parsing it.
  for (auto end = Clock::now() + std::chrono::seconds(2); Clock::now() < end;) {
    monitor.drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto start = Clock::now();
  monitor.key('0');  // controller none: steps without the step 2 guard
  monitor.key('w');
  while (since(start) < 5.0) {
    monitor.drain();
    watch(0.05, start);
  }
  EXPECT_TRUE(walked) << "no walk from the monitor's w key";
  EXPECT_LT(stood_at, 0.0) << "stood at " << stood_at << " s while the monitor renewed the walk";
  monitor.kill_now();
  const auto killed = Clock::now();
  stood_at = -1.0;
  const double cycle = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE).gait.period;  // teleop walks with it
  watch(1.0 + cycle + kSlack + 0.5, killed);
  ASSERT_GE(stood_at, 0.0) << "still walking after the monitor died";
  EXPECT_LE(stood_at, 1.0 + cycle + kSlack);
  EXPECT_TRUE(robot_->running()) << robot_->logs();
}

}  // namespace
}  // namespace hexapod::interop_test
