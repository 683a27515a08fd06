// Reliability: a lossy network between the gateway and the control service. Two network
// namespaces joined by a veth pair: the gateway (loopback backend) and hexapod_cmd on the robot
// side, the control service on the other, so joint states, IMU (best effort) and joint commands
// cross the link and so do the gait commands (reliable) and their verdicts. Each side has a
// /dev/shm of its own, as two hosts have: otherwise Fast DDS would pass the samples through shared
// memory, round the veth (and one /dev/shm per process breaks discovery between the processes of
// one side: Fast DDS sees one host and then talks to it through shared memory only). One
// hexapod_monitor on each side counts what crosses.
//
// The kernel here has no sch_netem (CONFIG_NET_SCH_NETEM is not set, no modules), so the loss is
// an nftables rule on the ingress hook of each veth end that drops packets at random
// (`numgen random mod 100 < N drop`): tc netem's `loss N%`, in both directions.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "netns.hpp"
#include "robot_processes.hpp"
#include "wait.hpp"

namespace hexapod::interop_test {
namespace {

using Clock = std::chrono::steady_clock;
using SysClock = std::chrono::system_clock;
using std::chrono::milliseconds;
using hexapod::test::hold_for;

constexpr double kSafeTimeoutS = 0.5;

// Runs argv to completion; exit code, stdout + stderr in *out.
int run(const std::vector<std::string>& argv, std::string* out = nullptr, std::chrono::seconds timeout = std::chrono::seconds(30)) {
  Child c(argv, dds::test::temp_path("run.err"), dds::test::temp_path("run.out"));
  const auto rc = c.wait(timeout);
  if (out != nullptr) *out = c.stdout_text() + c.stderr_text();
  return rc.value_or(-1);
}

// argv with `dir` bind-mounted on /dev/shm, in the mount namespace that ip netns exec makes.
std::vector<std::string> with_shm(const std::string& dir, std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"/bin/sh", "-c", "mount --bind \"$0\" /dev/shm && exec \"$@\"", dir});
  return argv;
}

// When each side's nft ran: its rule is in force somewhere between start and end.
struct LossSet {
  SysClock::time_point robot, control;  // nft started, robot side first
  double robot_ms = 0.0, control_ms = 0.0;  // how long each nft took
};

// Drops `percent` % of the packets arriving at each veth end (0: none, 100: an outage).
LossSet set_loss(const NetnsPair& net, int percent) {
  std::vector<SysClock::time_point> started;
  std::vector<double> took;
  for (const auto& [ns, dev] : {std::make_pair(net.robot(), net.robot_if()), std::make_pair(net.monitor(), net.monitor_if())}) {
    const std::string file = dds::test::temp_path("loss_" + dev + ".nft");
    std::ofstream(file) << "table netdev hexapod_loss {\n  chain in {\n    type filter hook ingress device \"" << dev
                        << "\" priority 0; policy accept;\n  }\n}\nflush chain netdev hexapod_loss in\n"
                        << (percent <= 0    ? ""
                            : percent >= 100 ? "add rule netdev hexapod_loss in counter drop\n"
                                             : "add rule netdev hexapod_loss in numgen random mod 100 < " +
                                                   std::to_string(percent) + " counter drop\n");
    std::string out;
    started.push_back(SysClock::now());
    const int rc = run({HEXAPOD_IP, "netns", "exec", ns, HEXAPOD_NFT, "-f", file}, &out);
    took.push_back(std::chrono::duration<double, std::milli>(SysClock::now() - started.back()).count());
    std::remove(file.c_str());
    if (rc != 0) throw std::runtime_error("nft in " + ns + " failed: " + out);
  }
  return {started[0], started[1], took[0], took[1]};
}

// Packets the rule in namespace ns has dropped since the last set_loss.
long dropped(const std::string& ns) {
  std::string out;
  run({HEXAPOD_IP, "netns", "exec", ns, HEXAPOD_NFT, "list", "chain", "netdev", "hexapod_loss", "in"}, &out);
  std::smatch m;
  return std::regex_search(out, m, std::regex("counter packets ([0-9]+)")) ? std::stol(m[1]) : 0;
}

// The monitor's JSON lines, one per refresh.
std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() == '{' && line.back() == '}') lines.push_back(nlohmann::json::parse(line, nullptr, false));
  return lines;
}

// spdlog's "[2026-12-15 14:03:01.123]" stamps of the lines that contain `what`.
std::vector<SysClock::time_point> log_times(const std::string& log, const std::string& what) {
  std::vector<SysClock::time_point> t;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(what) == std::string::npos || line.size() < 25 || line[0] != '[') continue;
    std::tm tm{};
    if (strptime(line.c_str() + 1, "%Y-%m-%d %H:%M:%S", &tm) == nullptr) continue;
    tm.tm_isdst = -1;
    const int ms = std::atoi(line.c_str() + 21);
    t.push_back(SysClock::from_time_t(std::mktime(&tm)) + milliseconds(ms));
  }
  return t;
}
std::size_t count_between(const std::vector<SysClock::time_point>& ts, SysClock::time_point t0, SysClock::time_point t1) {
  std::size_t n = 0;
  for (const auto& t : ts) n += t >= t0 && t < t1 ? 1 : 0;
  return n;
}
double first_after_ms(const std::vector<SysClock::time_point>& ts, SysClock::time_point t0) {
  for (const auto& t : ts)
    if (t >= t0) return std::chrono::duration<double, std::milli>(t - t0).count();
  return -1.0;
}

class LossyNetwork : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    for (const auto* d : {&robot_shm_, &control_shm_}) ASSERT_EQ(::mkdir(d->c_str(), 0700), 0) << *d;
  }
  void TearDown() override {
    for (const auto* d : {&robot_shm_, &control_shm_}) std::system(("rm -rf '" + *d + "'").c_str());
  }

  RobotOptions side(const std::string& ns, const char* profile) const {
    RobotOptions o;
    o.profile = profile;
    o.netns = ns;
    return o;
  }
  std::vector<std::string> robot_side(const NetnsPair& net, const std::string& exe, std::vector<std::string> extra) const {
    auto argv = service_args(exe, side(net.robot(), "hexapod_participant_robot_net"));
    argv.insert(argv.end(), extra.begin(), extra.end());
    return in_netns(net.robot(), with_shm(robot_shm_, argv));
  }
  std::vector<std::string> control_side(const NetnsPair& net, const std::string& exe, std::vector<std::string> extra) const {
    auto argv = service_args(exe, side(net.monitor(), "hexapod_participant_monitor_net"));
    argv.insert(argv.end(), extra.begin(), extra.end());
    return in_netns(net.monitor(), with_shm(control_shm_, argv));
  }
  // hexapod_cmd on the robot side; its gait command crosses to the control service.
  int cmd(const NetnsPair& net, const std::string& what, std::string* out, double* ms) {
    std::vector<std::string> a{what, "--timeout", "20"};
    if (what == "walk") a.insert(a.end(), {"--for", "600", "--background"});  // renewed until another command or an outage
    const auto args = robot_side(net, "hexapod_cmd", a);
    const auto t = Clock::now();
    const int rc = run(args, out, std::chrono::seconds(40));
    if (ms != nullptr) *ms = std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    return rc;
  }

  // Each side's /dev/shm: a directory of the host's (a tmpfs).
  const std::string robot_shm_ = "/dev/shm/hexapod_netns_" + std::to_string(::getpid()) + "_robot";
  const std::string control_shm_ = "/dev/shm/hexapod_netns_" + std::to_string(::getpid()) + "_control";
};

TEST_F(LossyNetwork, TenPercentLossDegradesSensorsWithoutAFaultStormAndAnOutageIsHandled) {
  NetnsPair net(/*multicast_route=*/true);
  const std::string gw_summary = dds::test::temp_path("gateway.json"), ctl_summary = dds::test::temp_path("control.json");
  Child gateway(robot_side(net, "hexapod_gateway", {"--backend", "loopback", "--safe-timeout", std::to_string(kSafeTimeoutS),
                                                    "--summary", gw_summary}),
                dds::test::temp_path("gateway.err"));
  Child control(control_side(net, "hexapod_control", {"--summary", ctl_summary}), dds::test::temp_path("control.err"));
  // Monitors: on the control's side it counts joint states and IMU that crossed; on the robot's
  // side, joint commands.
  Child mon_c(control_side(net, "hexapod_monitor", {"--json", "--refresh", "0.25"}), dds::test::temp_path("mon_c.err"),
              dds::test::temp_path("mon_c.out"));
  Child mon_r(robot_side(net, "hexapod_monitor", {"--json", "--refresh", "0.25"}), dds::test::temp_path("mon_r.err"),
              dds::test::temp_path("mon_r.out"));
  auto logs = [&] { return "gateway: " + gateway.stderr_text() + "\ncontrol: " + control.stderr_text(); };

  std::string out;
  ASSERT_EQ(cmd(net, "stand", &out, nullptr), 0) << out << logs();

  // What each monitor has printed so far: cumulative counts per topic, the gait state.
  struct Snapshot {
    Clock::time_point t;
    std::vector<nlohmann::json> c, r;  // control side, robot side
    const nlohmann::json& lc() const { return c.back(); }
    const nlohmann::json& lr() const { return r.back(); }
  };
  auto snap = [&] { return Snapshot{Clock::now(), json_lines(mon_c.stdout_text()), json_lines(mon_r.stdout_text())}; };
  auto rate = [](const Snapshot& a, const Snapshot& b, bool control_side, const char* topic) {
    const auto& ja = control_side ? a.lc() : a.lr();
    const auto& jb = control_side ? b.lc() : b.lr();
    // On the monitor's clock: the test's snapshot times are up to a refresh (0.25 s) after the
    // lines they read, a 6 % error on the 4 s reference window that could flip the ratios below.
    return (jb["topics"][topic]["count"].get<double>() - ja["topics"][topic]["count"].get<double>()) /
           (jb["elapsed_s"].get<double>() - ja["elapsed_s"].get<double>());
  };
  // Share of the control-side monitor's views between a and b that show the gait walking.
  auto walking_share = [](const Snapshot& a, const Snapshot& b) {
    int walking = 0, n = 0;
    for (std::size_t i = a.c.size(); i < b.c.size(); ++i, ++n) {
      const std::string phase = b.c[i].value("gait", nlohmann::json::object()).value("phase", "");
      walking += phase == "step2" || phase == "step3" || phase == "step4" ? 1 : 0;
    }
    return n == 0 ? 0.0 : static_cast<double>(walking) / n;
  };
  auto is_walking = [](const nlohmann::json& j) {
    const std::string phase = j.value("gait", nlohmann::json::object()).value("phase", "");
    return phase == "step2" || phase == "step3" || phase == "step4";
  };

  // Walk until the control-side monitor shows walking without a fault 1.5 s after an accepted
  // command. A gap of 3 periods in the data holds the gait until the next command (the policy);
  // then walk is sent again, as an operator would, and counted. False after `limit`.
  int walk_commands = 0;
  double first_accepted_ms = -1.0;
  auto walk_until_walking = [&](std::chrono::seconds limit, Snapshot* last) {
    const auto from = Clock::now();
    while (Clock::now() - from < limit) {
      ++walk_commands;
      if (cmd(net, "walk", &out, nullptr) != 0) {
        std::this_thread::sleep_for(milliseconds(200));  // a retry's pause
        continue;
      }
      if (first_accepted_ms < 0.0) first_accepted_ms = std::chrono::duration<double, std::milli>(Clock::now() - from).count();
      // Fixed: the walk must still be on 1.5 s after the accepted command (a gap in the data
      // would have held it by then); waiting for "walking" would accept a walk about to hold.
      hold_for(milliseconds(1500));
      *last = snap();
      if (!last->c.empty() && is_walking(last->lc()) && !last->lc()["gait"]["fault"].get<bool>()) return true;
    }
    return false;
  };

  // 1. No loss: the reference rates.
  Snapshot clean0;
  ASSERT_TRUE(walk_until_walking(std::chrono::seconds(25), &clean0)) << out << logs();
  hold_for(milliseconds(4000));  // fixed: the 4 s reference window of the rates
  const Snapshot clean1 = snap();
  ASSERT_FALSE(clean0.r.empty()) << mon_r.stderr_text();
  const std::size_t clean_walks = static_cast<std::size_t>(walk_commands);

  // 2. 10 % loss both ways: 10 gait commands from the robot's side, one after the other.
  const auto loss_from = set_loss(net, 10).robot;
  const Snapshot lossy0 = snap();
  int accepted = 0;
  std::vector<double> cmd_ms;
  for (int k = 0; k < 10; ++k) {
    double ms = 0.0;
    const int rc = cmd(net, "walk", &out, &ms);
    accepted += rc == 0 ? 1 : 0;
    EXPECT_EQ(rc, 0) << out;
    cmd_ms.push_back(ms);
  }
  hold_for(milliseconds(500));  // fixed: the end of the lossy window (rates are on the monitors' own clock)
  const Snapshot lossy1 = snap();
  const long dropped_r = dropped(net.robot()), dropped_c = dropped(net.monitor());
  const auto loss_to = SysClock::now();
  const double lossy_s = std::chrono::duration<double>(lossy1.t - lossy0.t).count();

  // 3. Outage: every packet dropped for 1.5 s, past the control's deadline and the gateway's
  // safe timeout; then the link is back and a new walk command resumes the walk.
  const LossSet outage_set = set_loss(net, 100);
  const auto outage_robot = outage_set.robot, outage_control = outage_set.control;
  hold_for(milliseconds(1500));  // fixed: the outage itself, past the deadlines and the safe timeout
  const Snapshot outage = snap();
  set_loss(net, 0);
  walk_commands = 0;
  first_accepted_ms = -1.0;
  Snapshot after;
  const bool resumed = walk_until_walking(std::chrono::seconds(25), &after);
  const int resume_tries = walk_commands;
  const double resume_ms = first_accepted_ms;

  const std::string ctl_log = control.stderr_text(), gw_log = gateway.stderr_text();
  const auto ctl_faults = log_times(ctl_log, "deadline: holding the stance");  // joint states or IMU
  const auto miss_logs = log_times(ctl_log + gw_log, "deadline missed");       // the rate-limited warnings
  const std::size_t lossy_faults = count_between(ctl_faults, loss_from, loss_to);
  const std::size_t lossy_gw_holds = count_between(log_times(gw_log, "-> hold ("), loss_from, loss_to);
  const std::size_t lossy_miss_logs = count_between(miss_logs, loss_from, loss_to);
  // Joint states cross into the control's side, joint commands into the robot's: each measured
  // from when its side's rule went in (an upper bound: it includes nft's start-up).
  const double ctl_fault_ms = first_after_ms(ctl_faults, outage_control);
  const double gw_hold_ms = first_after_ms(log_times(gw_log, "-> hold ("), outage_robot);
  const double gw_safe_ms = first_after_ms(log_times(gw_log, "-> safe ("), outage_robot);

  gateway.signal(SIGTERM);
  control.signal(SIGTERM);
  mon_c.signal(SIGINT);
  mon_r.signal(SIGINT);
  EXPECT_EQ(gateway.wait(std::chrono::seconds(10)).value_or(-1), 0) << "gateway log tail:\n"
      << gateway.stderr_text().substr(gateway.stderr_text().size() > 3000 ? gateway.stderr_text().size() - 3000 : 0);
  EXPECT_EQ(control.wait(std::chrono::seconds(10)).value_or(-1), 0) << "control log tail:\n"
      << control.stderr_text().substr(control.stderr_text().size() > 3000 ? control.stderr_text().size() - 3000 : 0);
  std::ifstream gs(gw_summary), cs(ctl_summary);
  const auto gsum = nlohmann::json::parse(gs, nullptr, false), csum = nlohmann::json::parse(cs, nullptr, false);
  std::remove(gw_summary.c_str());
  std::remove(ctl_summary.c_str());

  const double js0 = rate(clean0, clean1, true, "joint_states"), js1 = rate(lossy0, lossy1, true, "joint_states");
  const double imu0 = rate(clean0, clean1, true, "imu"), imu1 = rate(lossy0, lossy1, true, "imu");
  const double jc0 = rate(clean0, clean1, false, "joint_commands"), jc1 = rate(lossy0, lossy1, false, "joint_commands");
  const double walk0 = walking_share(clean0, clean1), walk1 = walking_share(lossy0, lossy1);
  std::sort(cmd_ms.begin(), cmd_ms.end());
  std::printf("no loss, %.1f s: joint_states %.1f Hz, imu %.1f Hz (into the control's side), joint_commands %.1f Hz (into "
              "the robot's); walking %.0f %% of the time\n",
              std::chrono::duration<double>(clean1.t - clean0.t).count(), js0, imu0, jc0, 100 * walk0);
  std::printf("10%% loss, %.1f s: joint_states %.1f Hz (%.0f %%), imu %.1f Hz (%.0f %%), joint_commands %.1f Hz (%.0f %%); "
              "nft dropped %ld packets into the robot's side, %ld into the control's\n",
              lossy_s, js1, 100 * js1 / js0, imu1, 100 * imu1 / imu0, jc1, 100 * jc1 / jc0, dropped_r, dropped_c);
  std::printf("10%% loss: %d/10 gait commands accepted, hexapod_cmd p50 %.0f ms, max %.0f ms; control sensor-deadline holds "
              "%zu, gateway holds %zu, deadline-miss log lines %zu; walking %.0f %% of the time\n",
              accepted, cmd_ms[5], cmd_ms[9], lossy_faults, lossy_gw_holds, lossy_miss_logs, 100 * walk1);
  std::printf("outage: control hold (fault \"%s\") after %.0f ms, gateway hold after %.0f ms, safe after %.0f ms; a walk "
              "command accepted %.0f ms after the link came back, walking 1.5 s later: %s (%d walk command(s))\n"
              "before the loss: %zu walk command(s) until walking; the outage's nft took %.0f ms (robot), %.0f ms (control)\n",
              outage.lc()["gait"].value("fault_reason", "").c_str(), ctl_fault_ms, gw_hold_ms, gw_safe_ms, resume_ms,
              resumed ? "yes" : "no", resume_tries, clean_walks, outage_set.robot_ms, outage_set.control_ms);
  std::printf("summaries: gateway %s\ncontrol %s\n", gsum.dump().c_str(), csum.dump().c_str());

  // Degraded, not dead: about 90 % of each best-effort sensor stream gets through, and about
  // 81 % of the joint commands (a lost joint state is a command not sent, then 10 % of the rest).
  EXPECT_GT(js1, 0.75 * js0);
  EXPECT_LT(js1, 0.97 * js0);
  EXPECT_GT(jc1, 0.65 * jc0);
  EXPECT_GT(dropped_r, 0);
  EXPECT_GT(dropped_c, 0);
  // Reliable: every gait command arrived and was answered.
  EXPECT_EQ(accepted, 10);
  // No fault storm. A hold needs 3 consecutive samples of one stream lost, at 10 % loss about
  // 0.1^3 x 0.9 x 50 Hz x 2 streams = 0.09 per second (the policy: a gap of 3 periods is a
  // fault); allowed: one per 3 s. The deadline-miss warnings stay rate-limited (at most one a
  // second per topic and service: 3 topics here). And the robot walks most of the time.
  EXPECT_LE(lossy_faults, static_cast<std::size_t>(lossy_s / 3.0)) << ctl_log;
  EXPECT_LE(lossy_miss_logs, static_cast<std::size_t>(3 * (lossy_s + 1)));
  EXPECT_GT(walk1, 0.5);
  // The outage: detected and handled by both services, within their budgets: the threshold (3
  // periods), one requested deadline of slack, and the nft run that put the rule in (timed from
  // its start, the rule in force by its end).
  EXPECT_GE(ctl_fault_ms, 0.0) << ctl_log;
  EXPECT_LT(ctl_fault_ms, 120.0 + outage_set.control_ms);
  EXPECT_TRUE(outage.lc()["gait"]["fault"].get<bool>()) << outage.lc().dump();
  EXPECT_EQ(outage.lc()["gait"]["phase"], "hold") << outage.lc().dump();
  EXPECT_GE(gw_hold_ms, 0.0) << gw_log;
  EXPECT_LT(gw_hold_ms, 120.0 + outage_set.robot_ms);
  // The safe timeout runs from the last command received. The outage follows the 10 % loss, so
  // the last one or two commands before it may have been lost already, and the timeout started
  // one or two periods before the outage's time stamp (measured once: 498 ms). Three lost in a
  // row (0.1 %) is the lower bound's allowance.
  EXPECT_GE(gw_safe_ms, 1e3 * kSafeTimeoutS - 3 * 20.0);
  EXPECT_LT(gw_safe_ms, 1e3 * kSafeTimeoutS + 120.0 + outage_set.robot_ms);
  // And recovered on a new command (within 25 s, walk resent after a new hold).
  EXPECT_TRUE(resumed) << out << (after.c.empty() ? "" : after.lc().dump());
}

// Walks need a live operator: hexapod_cmd walk --for 120 on another host (the monitor side of
// the pair) walks the robot (gateway and control on the robot side) by renewing a 2 s lease; when
// the operator's link goes down the renewals stop and the robot stands within the lease and a
// gait cycle, long before --for. Seen by a monitor on the robot side.
TEST_F(LossyNetwork, AnOperatorWhoseLinkDropsStopsTheRobotWithinOneLease) {
  NetnsPair net(/*multicast_route=*/true);
  Child gateway(robot_side(net, "hexapod_gateway", {"--backend", "loopback", "--safe-timeout", std::to_string(kSafeTimeoutS)}),
                dds::test::temp_path("gateway.err"));
  Child control(robot_side(net, "hexapod_control", {}), dds::test::temp_path("control.err"));
  Child mon(robot_side(net, "hexapod_monitor", {"--json", "--refresh", "0.1"}), dds::test::temp_path("mon_r.err"),
            dds::test::temp_path("mon_r.out"));
  auto logs = [&] { return "gateway: " + gateway.stderr_text() + "\ncontrol: " + control.stderr_text(); };
  auto operator_cmd = [&](std::vector<std::string> a) { return control_side(net, "hexapod_cmd", std::move(a)); };
  std::string out;
  ASSERT_EQ(run(operator_cmd({"stand", "--timeout", "20"}), &out), 0) << out << logs();
  Child walker(operator_cmd({"walk", "--for", "120", "--lease", "2", "--gait-period", "0.8", "--timeout", "20"}),
               dds::test::temp_path("walker.err"), dds::test::temp_path("walker.out"));
  auto phase = [&] {
    const auto lines = json_lines(mon.stdout_text());
    return lines.empty() ? std::string() : lines.back().value("gait", nlohmann::json::object()).value("phase", "");
  };
  auto stepping = [&] { const std::string p = phase(); return p == "step2" || p == "step3" || p == "step4"; };
  ASSERT_TRUE(hexapod::test::wait_until(stepping, std::chrono::seconds(20))) << walker.stderr_text() << logs();
  // Renewed across the link: still walking after more than a lease.
  hold_for(std::chrono::milliseconds(2500));
  ASSERT_TRUE(stepping()) << "phase " << phase() << " before the link went down; " << walker.stderr_text();
  ASSERT_TRUE(ip({"-n", net.monitor(), "link", "set", net.monitor_if(), "down"}));
  const auto down = Clock::now();
  ASSERT_TRUE(hexapod::test::wait_until([&] { return phase() == "step1-stand"; }, std::chrono::seconds(6)))
      << "still " << phase() << " 6 s after the operator's link went down";
  const double stood_ms = std::chrono::duration<double, std::milli>(Clock::now() - down).count();
  ::testing::Test::RecordProperty("stop_after_link_down_ms", static_cast<int>(stood_ms));
  std::printf("the robot stood %.0f ms after the operator's link went down (lease 2 s, gait period 0.8 s)\n", stood_ms);
  EXPECT_LE(stood_ms, 1000.0 * (2.0 + 0.8 + 0.5));  // lease, a gait cycle, slack (the monitor's 0.1 s views included)
  EXPECT_TRUE(gateway.running() && control.running()) << logs();
}

}  // namespace
}  // namespace hexapod::interop_test
