// Walk leases: a WALK lasts GaitCommand.lease_duration (2 s by default, 5 s at most) unless its
// sender renews it (RENEW with its id: hexapod_cmd walk --for S, hexapod_monitor --teleop); an
// expired walk stops at the gait's next safe phase, as STOP does, so a frozen or vanished sender
// stops the robot within one lease. Real processes: gateway (loopback) and hexapod_control;
// hexapod_cmd, hexapod_monitor and the test's own participant.
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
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
  std::vector<std::string> cmd_argv(std::vector<std::string> args) const {
    RobotOptions o;
    o.ros_namespace = kNs;
    o.profile = kProfile;
    auto argv = service_args("hexapod_cmd", o);
    argv.insert(argv.begin() + 1, args.begin(), args.end());
    return argv;
  }
  int cmd(std::vector<std::string> args) {
    Child c(cmd_argv(std::move(args)), dds::test::temp_path("lease_cmd.err"));
    return c.wait(std::chrono::seconds(30)).value_or(-1);
  }
  // Watches until the robot walks, at most `limit` s.
  bool watch_until_walking(double limit, Clock::time_point t0) {
    for (const auto end = Clock::now() + std::chrono::duration<double>(limit); !walked && Clock::now() < end;) watch(0.01, t0);
    return walked;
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

// One WALK, no renewal: the robot walks one lease and stops by itself.
TEST_F(WalkLease, AWalkOfOneLeaseStopsByItselfAtTheNextSafePhase) {
  ASSERT_EQ(cmd({"walk", "--lease", "2", "--gait-period", "0.8"}), 0) << robot_->logs();
  const auto accepted = Clock::now();  // the lease began a GaitState round trip before
  watch(2.0 + kGaitPeriod + kSlack + 1.0, accepted);  // 1 s more: it stays standing
  EXPECT_TRUE(walked);
  ASSERT_GE(stood_at, 0.0) << "still walking " << 2.0 + kGaitPeriod + kSlack + 1.0 << " s after a walk of one 2 s lease";
  EXPECT_GE(stood_at, 2.0 - 0.2) << "stopped before its lease ran out";
  EXPECT_LE(stood_at, 2.0 + kGaitPeriod + kSlack);
  EXPECT_FALSE(walked_again);
  EXPECT_EQ(phase, kStand);
  EXPECT_FALSE(last.fault()) << last.fault_reason();
  EXPECT_TRUE(robot_->running()) << robot_->logs();
}

// walk --for 4 outlives its 2 s lease by renewing it, then sends STOP and exits 0.
TEST_F(WalkLease, WalkForRenewsPastItsLeaseThenStops) {
  const auto start = Clock::now();
  Child walker(cmd_argv({"walk", "--for", "4", "--lease", "2", "--gait-period", "0.8"}), dds::test::temp_path("walker.err"),
               dds::test::temp_path("walker.out"));
  ASSERT_TRUE(watch_until_walking(10.0, start)) << walker.stderr_text() << robot_->logs();
  const auto walking = Clock::now();
  std::optional<int> rc;
  while (!(rc = walker.poll()) && since(start) < 20.0) watch(0.02, walking);
  ASSERT_TRUE(rc.has_value()) << "walk --for 4 still running after 20 s";
  EXPECT_EQ(*rc, 0) << walker.stdout_text() << walker.stderr_text();
  EXPECT_GE(since(walking), 4.0 - 0.5) << "the walk ended before --for";
  // The renewals carried it past its 2 s lease (unrenewed, it stands within 2 + 0.8 s). It may
  // stand on the STOP before the walker's process is gone: that is after --for.
  if (stood_at >= 0.0) {
    EXPECT_GE(stood_at, 4.0 - 0.5) << "stood " << stood_at << " s into a renewed 4 s walk";
  } else {
    watch(kGaitPeriod + kSlack, Clock::now());
    EXPECT_GE(stood_at, 0.0) << "still walking after walk --for sent STOP";
  }
  EXPECT_NE(walker.stdout_text().find("stop accepted"), std::string::npos) << walker.stdout_text();
}

// A frozen operator (SIGSTOP: a hung laptop, as far as the robot can tell) renews nothing, and
// the robot stops within its one lease and a gait cycle, not at the walk's --for of 60 s. Once the
// operator thaws, it ends with an error: the walk never restarts by itself.
TEST_F(WalkLease, AFrozenOperatorStopsTheRobotWithinOneLease) {
  const auto start = Clock::now();
  Child walker(cmd_argv({"walk", "--for", "60", "--lease", "2", "--gait-period", "0.8"}), dds::test::temp_path("walker.err"),
               dds::test::temp_path("walker.out"));
  ASSERT_TRUE(watch_until_walking(10.0, start)) << walker.stderr_text() << robot_->logs();
  watch(2.5, start);  // more than a lease: renewals keep it walking
  ASSERT_LT(stood_at, 0.0) << "stood before the operator froze";
  walker.signal(SIGSTOP);
  const auto frozen = Clock::now();
  watch(2.0 + kGaitPeriod + kSlack + 0.5, frozen);
  ASSERT_GE(stood_at, 0.0) << "still walking " << 2.0 + kGaitPeriod + kSlack + 0.5 << " s after the operator froze";
  ::testing::Test::RecordProperty("stop_after_freeze_ms", static_cast<int>(1000.0 * stood_at));
  std::printf("robot stood %.0f ms after the operator froze (lease 2 s, gait period 0.8 s)\n", 1000.0 * stood_at);
  EXPECT_LE(stood_at, 2.0 + kGaitPeriod + kSlack);
  walker.signal(SIGCONT);
  const auto rc = walker.wait(std::chrono::seconds(5));
  ASSERT_TRUE(rc.has_value()) << "the thawed operator went on";
  // Refused (1: its renewal came too late) or silent (4: the answers it missed while frozen had
  // not arrived when it looked), whichever it sees first: never 0, and never walking again.
  EXPECT_TRUE(*rc == 1 || *rc == 4) << *rc << "\n" << walker.stdout_text() << walker.stderr_text();
  watch(1.0, frozen);
  EXPECT_FALSE(walked_again) << "the walk restarted after the operator thawed";
  EXPECT_TRUE(robot_->running()) << robot_->logs();
}

// Another sender's command that the control refuses (here a stale renewal: a RENEW of a walk
// that is not running) changes nothing for the walk --for that is running: it keeps renewing.
TEST_F(WalkLease, ARefusedCommandOfAnotherSenderDoesNotEndTheWalk) {
  auto writer = ctx_->create_writer<hexapod_msgs::msg::GaitCommand>(dds::topics::kGaitCommand, profiles::kGaitCommand.writer);
  const auto start = Clock::now();
  Child walker(cmd_argv({"walk", "--for", "60", "--lease", "2", "--gait-period", "0.8"}), dds::test::temp_path("walker.err"),
               dds::test::temp_path("walker.out"));
  ASSERT_TRUE(watch_until_walking(10.0, start)) << walker.stderr_text() << robot_->logs();
  hexapod_msgs::msg::GaitCommand stale;
  stale.command(hexapod_msgs::msg::GaitCommand_Constants::RENEW);
  stale.command_id(77);
  for (int i = 0; i < 3; ++i) {
    stale.header().stamp(dds::ros_now());
    writer.write(stale);
    watch(0.3, start);
  }
  EXPECT_FALSE(last.last_command_id() == 77 && last.last_command_accepted());
  watch(2.5, start);  // more than a lease: the walker renewed through the refusals
  EXPECT_TRUE(walker.running()) << walker.stdout_text() << walker.stderr_text();
  EXPECT_LT(stood_at, 0.0) << "stood at " << stood_at << " s: the refusal ended the walk";
  walker.signal(SIGTERM);
  EXPECT_EQ(walker.wait(std::chrono::seconds(10)).value_or(-1), 130) << walker.stderr_text();
}

// SIGTERM (or Ctrl-C) to walk --for stops the robot at once (a STOP, not the lease) and exits 130.
TEST_F(WalkLease, SigtermToTheWalkerSendsStop) {
  const auto start = Clock::now();
  Child walker(cmd_argv({"walk", "--for", "60", "--lease", "5", "--gait-period", "0.8"}), dds::test::temp_path("walker.err"),
               dds::test::temp_path("walker.out"));
  ASSERT_TRUE(watch_until_walking(10.0, start)) << walker.stderr_text() << robot_->logs();
  walker.signal(SIGTERM);
  const auto term = Clock::now();
  const auto rc = walker.wait(std::chrono::seconds(10));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 130) << walker.stderr_text();
  watch(kGaitPeriod + kSlack + 0.3, term);
  ASSERT_GE(stood_at, 0.0) << "still walking after the walker's SIGTERM: phase " << phase << ", last command "
                           << last.last_command_id() << (last.last_command_accepted() ? " accepted" : " refused") << " ("
                           << last.reason() << "); walker: " << walker.stdout_text() << walker.stderr_text();
  EXPECT_LE(stood_at, kGaitPeriod + kSlack) << "stood at the lease's end, not on the STOP";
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
