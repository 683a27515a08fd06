// Reliability under load: a command storm from another process, a soak of simulated
// walking, and a recorder that loses no stability sample. Real processes over Fast DDS; figures
// are printed so docs/reliability-load.md can quote them.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "robot_fixture.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using nlohmann::json;
using hexapod::test::wait_until;

double env_or(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atof(v) : fallback;
}

// Resident set size of a process, KiB (VmRSS of /proc/PID/status); -1 if unreadable.
long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return json::object();
  return json::parse(in, nullptr, false);
}

// SIGINT and wait: the service writes its --summary on the way out.
int stop(Child& c) {
  c.signal(SIGINT);
  return c.wait(std::chrono::seconds(15)).value_or(-1);
}

struct Csv {
  std::vector<std::uint64_t> seq;
  std::size_t bad_lines = 0;  // wrong number of fields
  bool ends_with_newline = false;
  std::string header;
};

// The recorder's file: header, then one line per sample, seq the last of 18 fields.
Csv read_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Csv c;
  c.ends_with_newline = !text.empty() && text.back() == '\n';
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, c.header);
  while (std::getline(lines, line)) {
    if (std::count(line.begin(), line.end(), ',') != 17) {
      ++c.bad_lines;
      continue;
    }
    c.seq.push_back(std::stoull(line.substr(line.rfind(',') + 1)));
  }
  return c;
}

std::size_t seq_gaps(const std::vector<std::uint64_t>& seq) {
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < seq.size(); ++i) gaps += seq[i] != seq[i - 1] + 1 ? 1 : 0;
  return gaps;
}

class Reliability : public RobotFixture {
 protected:
  // The gait phase a fresh GaitState reports (published at least once a second).
  int current_phase() {
    auto r = ctx_->create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, dds::profiles::kState.reader);
    hexapod_msgs::msg::GaitState g;
    const auto end = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < end) {
      if (r.take_latest(g)) return g.fault() ? -1 : g.phase();
      std::this_thread::sleep_for(milliseconds(10));
    }
    return -2;
  }
  std::string path(const char* stem) const { return dds::test::temp_path(stem); }
  void TearDown() override {
    for (const char* f : {"gw.json", "ctl.json", "storm.json", "probe.jsonl", "gw.events", "ctl.events", "attribution.json"})
      ::unlink(path(f).c_str());
  }
};

// Deadline misses and losses both services count; all must be zero. The deadlines asserted are the
// requested ones (3 periods), the contract a reader acts on: a miss there is a hold. The writers'
// offered deadlines (2 periods) are a tighter self-check, printed but not asserted: this shared
// 2-core VM now and then stalls even a SCHED_FIFO thread by 10-30 ms (the gateway's own cycle work
// measured 27 ms once instead of 4), which crosses 40 ms but not 60 ms.
void expect_no_loss(const json& gw, const json& ctl) {
  EXPECT_EQ(gw.value("commands_lost", -1), 0) << gw.dump();  // superseded ones arrived: printed, not lost
  EXPECT_EQ(gw.value("command_samples_lost", -1), 0) << gw.dump();
  EXPECT_EQ(gw.value("invalid_commands", -1), 0) << gw.dump();
  EXPECT_EQ(ctl.value("joint_state_samples_lost", -1), 0) << ctl.dump();
}

void expect_no_miss_no_loss(const json& gw, const json& ctl) {
  std::printf("offered deadline misses (not asserted): control's joint commands %lld, gateway's joint states %lld\n",
              ctl.value("command_deadline_offered_missed", -1LL), gw.value("state_deadline_offered_missed", -1LL));
  EXPECT_EQ(gw.value("overruns", -1), 0) << gw.dump();
  EXPECT_EQ(gw.value("command_deadline_missed", -1), 0) << gw.dump();
  EXPECT_EQ(ctl.value("joint_state_deadline_missed", -1), 0) << ctl.dump();
  EXPECT_EQ(ctl.value("imu_deadline_missed", -1), 0) << ctl.dump();
  expect_no_loss(gw, ctl);
}

TEST_F(Reliability, CommandStormIsAnsweredCommandByCommand) {
  const auto count = static_cast<std::uint64_t>(env_or("HEXAPOD_STORM_COUNT", 100000));
  const double rate = env_or("HEXAPOD_STORM_RATE", 0.0);
  start_gateway({"--summary", path("gw.json")});
  start_control({"--summary", path("ctl.json"), "--controller", "linear-small"});
  ASSERT_EQ(cmd({"stand"}), 0);
  ASSERT_EQ(cmd({"walk"}), 0);  // one 2 s lease, no renewals: the counts below are the storm's and these two
  std::this_thread::sleep_for(std::chrono::seconds(1));  // a fixed second of walking before the RSS baseline (no state)
  const long rss_before = rss_kib(control_->pid());

  auto args = common_args("hexapod_storm");
  args[0] = HEXAPOD_STORM;
  args.insert(args.end(), {"--count", std::to_string(count), "--rate", std::to_string(rate), "--summary", path("storm.json")});
  const auto t0 = Clock::now();
  Child storm(args, path("storm.err"), path("storm.out"));
  std::vector<long> rss;  // control's RSS every 100 ms during the storm
  std::optional<int> storm_rc;
  while (!(storm_rc = storm.wait(milliseconds(0)))) {
    rss.push_back(rss_kib(control_->pid()));
    std::this_thread::sleep_for(milliseconds(100));  // pacing: an RSS sample every 100 ms
  }
  const double storm_s = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(*storm_rc, 0) << storm.stderr_text() << storm.stdout_text();
  const long rss_after = rss_kib(control_->pid());
  EXPECT_GE(current_phase(), 2);  // still walking (steps 2-4, no fault): no RELAX leaked
  EXPECT_LE(current_phase(), 4);
  ASSERT_EQ(stop(*control_), 0);
  ASSERT_EQ(stop(*gateway_), 0);

  const json s = read_json(path("storm.json"));
  const json ctl = read_json(path("ctl.json"));
  const json gw = read_json(path("gw.json"));
  const json& g = ctl["gait_commands"];
  const json& sent = s["sent_by_kind"];
  // Every command of the storm reached the control service and nothing of the wrong namespace did
  // (+2: stand and walk of hexapod_cmd).
  EXPECT_EQ(g.value("received", 0ull), count + 2) << g.dump();
  EXPECT_EQ(g.value("accepted", 0ull), sent.value("valid", 0ull) + 2) << g.dump() << s.dump();
  EXPECT_EQ(g.value("rejected", 0ull), count - sent.value("valid", 0ull)) << g.dump();
  // Each hostile kind rejected with its reason.
  std::map<std::string, std::uint64_t> expected = {
      {"walk parameters must be finite", sent.value("nan", 0ull) + sent.value("inf", 0ull)},
      {"step leaves the workspace", sent.value("huge_length", 0ull)},
      {"step_length", sent.value("negative_length", 0ull)},
      {"step_height", sent.value("huge_height", 0ull)},
      {"period", sent.value("bad_period", 0ull)},
      {"unknown command", sent.value("unknown_command", 0ull)},
      {"unknown controller", sent.value("unknown_controller", 0ull)}};
  for (auto it = expected.begin(); it != expected.end();) it = it->second == 0 ? expected.erase(it) : std::next(it);
  EXPECT_EQ(g["rejected_by_kind"].get<decltype(expected)>(), expected) << g.dump();
  EXPECT_GT(s.value("wrong_namespace_sent", 0ull), 0u);
  EXPECT_EQ(s.value("verdicts_wrong", -1), 0);
  EXPECT_GT(s.value("verdicts_checked", 0), 10);
  expect_no_miss_no_loss(gw, ctl);
  // Memory flat: what the reader's bounded history allocates it does in the first tenth.
  ASSERT_GE(rss.size(), 10u);
  const long rss_settled = rss[rss.size() / 10];
  EXPECT_LT(rss_after - rss_settled, 1024) << "KiB";
  std::printf("storm: %llu commands in %.1f s (send %.1f s, %llu write retries), %llu wrong-namespace, %d verdicts checked\n"
              "control RSS %ld KiB before, %ld at a tenth, %ld after (max %ld); gateway latency p99 %.0f us max %.0f us\n",
              static_cast<unsigned long long>(count), storm_s, s.value("send_s", 0.0),
              s.value("write_retries", 0ull), s.value("wrong_namespace_sent", 0ull), s.value("verdicts_checked", 0),
              rss_before, rss_settled, rss_after, *std::max_element(rss.begin(), rss.end()),
              gw.value("latency_p99_us", 0.0), gw.value("latency_max_us", 0.0));
  std::printf("control summary: %s\ngateway summary: %s\n", ctl.dump().c_str(), gw.dump().c_str());
}

// Simulated walking in real time (HEXAPOD_SOAK_S seconds, default 45; scripts/soak.sh 600 for the
// full 10 minutes). A short step (5 mm) keeps the robot on the simulated ground for 10 minutes.
// Every deadline miss and overrun of the soak must coincide with a stall of the machine that the
// stall probe, a SCHED_FIFO thread above the services on every CPU, measured beside it
// (bench/dds/attribute_misses.py, docs/stalls.md); a miss with no stall is the software's.
TEST_F(Reliability, SoakWalksWithFlatMemoryNoLossNoMissButTheMachines) {
  const double duration = env_or("HEXAPOD_SOAK_S", 45.0);
  // 1 ms wake-ups, stalls from 0.5 ms: a 22 ms tick needs only 2 ms of stall to overrun 20 ms.
  Child probe({HEXAPOD_STALL_PROBE, "--duration", std::to_string(duration + 120), "--period-us", "1000", "--threshold-us", "500",
               "--allow-normal", "--out", path("probe.jsonl")},
              path("probe.err"), path("probe.out"));
  auto gargs = common_args("hexapod_gateway");
  gargs.insert(gargs.end(), {"--backend", "sim", "--summary", path("gw.json"), "--event-log", path("gw.events")});
  gateway_ = std::make_unique<Child>(gargs, path("gateway.err"));
  start_control({"--summary", path("ctl.json"), "--event-log", path("ctl.events")});
  ASSERT_EQ(cmd({"stand"}), 0);
  // A walk lease covering the whole soak (the default of 60 s would stop a 10-minute one).
  ASSERT_EQ(cmd({"walk", "--background", "--step-length", "0.005", "--for", std::to_string(static_cast<int>(duration) + 60)}), 0);
  const double warm_up = std::min(10.0, duration / 4);
  struct Point { double t; long gw, ctl; };
  std::vector<Point> pts;
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, dds::profiles::kState.reader);
  hexapod_msgs::msg::GaitState g;
  double first_fault = -1.0;  // when GaitState first reported a fault (a missed sensor deadline holds the gait)
  const auto t0 = Clock::now();
  for (double t = 0.0; t < duration; t = std::chrono::duration<double>(Clock::now() - t0).count()) {
    pts.push_back({t, rss_kib(gateway_->pid()), rss_kib(control_->pid())});
    for (int k = 0; k < 20; ++k) {
      while (gait.take_latest(g))
        if (g.fault() && first_fault < 0.0) first_fault = std::chrono::duration<double>(Clock::now() - t0).count();
      std::this_thread::sleep_for(milliseconds(100));
    }
  }
  pts.push_back({duration, rss_kib(gateway_->pid()), rss_kib(control_->pid())});
  const int phase = current_phase();
  EXPECT_LT(first_fault, 0.0) << "first fault at " << first_fault << " s: " << g.fault_reason();
  ASSERT_EQ(stop(*control_), 0) << control_->stderr_text();
  ASSERT_EQ(stop(*gateway_), 0) << gateway_->stderr_text();
  EXPECT_GE(phase, 2);
  EXPECT_LE(phase, 4);
  ASSERT_EQ(stop(probe), 130) << probe.stderr_text();  // stopped before its --duration: 130
  const json ctl = read_json(path("ctl.json"));
  const json gw = read_json(path("gw.json"));
  expect_no_loss(gw, ctl);
  const long misses = gw.value("overruns", 0L) + gw.value("command_deadline_missed", 0L) +
                      ctl.value("joint_state_deadline_missed", 0L) + ctl.value("imu_deadline_missed", 0L);
  Child attribution({"/usr/bin/python3", HEXAPOD_ATTRIBUTE_MISSES, "--probe", path("probe.jsonl"), "--after", "0", "--tail", "0.5",
                     "--json", path("attribution.json"), path("gw.events"), path("ctl.events")},
                    path("attribution.err"), path("attribution.out"));
  ASSERT_EQ(attribution.wait(std::chrono::seconds(60)).value_or(-1), 0) << attribution.stderr_text();
  const json att = read_json(path("attribution.json"));
  std::printf("%s", attribution.stdout_text().c_str());
  // The events the summaries count (the gateway's overruns; requested misses, the deadlines readers
  // act on) and the control's tick overruns are in the logs with their times; each must coincide
  // with a measured stall.
  long unexplained = 0;
  for (const auto& svc : att["services"])
    for (const auto& e : svc["events"])
      if ((e["event"] == "overrun" || e["event"] == "requested_deadline_missed") && e["verdict"] == "unexplained") ++unexplained;
  EXPECT_EQ(unexplained, 0) << misses << " misses and overruns in the summaries; attribution:\n" << attribution.stdout_text();
  std::printf("soak: %ld misses and overruns in the summaries, %ld coinciding with no measured stall\n", misses, unexplained);
  EXPECT_GE(ctl.value("cycles", 0.0), duration / 1.6 - 3.0) << ctl.dump();  // walked the whole time
  // Memory flat after the warm-up: growth from the warm-up sample to the end, and the least-squares
  // slope over that span.
  const auto settled = std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.t >= warm_up; });
  ASSERT_NE(settled, pts.end());
  auto slope = [&](long Point::*f) {
    double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
    for (auto it = settled; it != pts.end(); ++it) {
      const double v = static_cast<double>((*it).*f);
      n += 1; st += it->t; sv += v; stt += it->t * it->t; stv += it->t * v;
    }
    return 60.0 * (n * stv - st * sv) / (n * stt - st * st);  // KiB per minute
  };
  const long gw_growth = pts.back().gw - settled->gw, ctl_growth = pts.back().ctl - settled->ctl;
  EXPECT_LT(gw_growth, 1024) << "KiB";
  EXPECT_LT(ctl_growth, 1024) << "KiB";
  std::printf("soak %.0f s: RSS gateway %ld -> %ld KiB (%+.1f KiB/min), control %ld -> %ld KiB (%+.1f KiB/min) after %.0f s warm-up\n"
              "control summary: %s\ngateway summary: %s\n",
              duration, settled->gw, pts.back().gw, slope(&Point::gw), settled->ctl, pts.back().ctl, slope(&Point::ctl),
              warm_up, ctl.dump().c_str(), gw.dump().c_str());
}

// A recorder running the whole run has every sample the control service says it published.
TEST_F(Reliability, RecorderGetsEveryStabilitySampleOfARun) {
  const std::string csv = path("stability.csv");
  Child monitor({bin("hexapod_monitor"), "--profile", "hexapod_participant_loopback", "--json", "--refresh", "1", "--record", csv},
                path("monitor.err"), path("monitor.out"));
  start_gateway({"--wait-subscribers", "2"});
  start_control({"--duration", "5", "--summary", path("ctl.json")});
  ASSERT_EQ(cmd({"stand"}), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background"}), 0);
  ASSERT_EQ(control_->wait(std::chrono::seconds(20)).value_or(-1), 0) << control_->stderr_text();
  // The control service waited for the acknowledgments: the recorder has every sample, and writes
  // (and flushes) a line for each. Wait for the lines of all of them before stopping it.
  const auto published_at_exit = read_json(path("ctl.json")).value("stability_published", 0ull);
  EXPECT_TRUE(wait_until([&] { return read_recording(csv).seq.size() >= published_at_exit; }, std::chrono::seconds(10),
                         milliseconds(50)))
      << "the recording did not reach the " << published_at_exit << " samples the control published within 10 s";
  ASSERT_EQ(stop(monitor), 0) << monitor.stderr_text();
  const json ctl = read_json(path("ctl.json"));
  const Csv c = read_recording(csv);
  const auto published = ctl.value("stability_published", 0ull);
  EXPECT_GT(published, 150u);  // about 5 s at 50 Hz
  EXPECT_EQ(c.bad_lines, 0u);
  ASSERT_FALSE(c.seq.empty());
  EXPECT_EQ(c.seq.front(), 1u);
  EXPECT_EQ(c.seq.back(), published);
  EXPECT_EQ(c.seq.size(), published);
  EXPECT_EQ(seq_gaps(c.seq), 0u);
  std::printf("recorder: %zu samples recorded of %llu published, seq %llu..%llu\n", c.seq.size(),
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(c.seq.front()),
              static_cast<unsigned long long>(c.seq.back()));
  ::unlink(csv.c_str());
}

// kill -9 of the recorder: the file is complete up to its last line, with no gap.
TEST_F(Reliability, RecordingKilledWithSigkillIsCompleteUpToItsLastLine) {
  const std::string csv = path("killed.csv");
  Child monitor({bin("hexapod_monitor"), "--profile", "hexapod_participant_loopback", "--json", "--refresh", "1", "--record", csv},
                path("monitor.err"), path("monitor.out"));
  start_gateway({"--wait-subscribers", "2"});
  start_control();
  ASSERT_EQ(cmd({"stand"}), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background"}), 0);
  // Recording: killed once it has more than 100 lines (the count checked below; ~2 s at 50 Hz).
  ASSERT_TRUE(wait_until([&] { return read_recording(csv).seq.size() > 100u; }, std::chrono::seconds(10), milliseconds(50)))
      << "the recorder wrote no more than 100 lines within 10 s of the walk";
  monitor.signal(SIGKILL);
  ASSERT_EQ(monitor.wait(std::chrono::seconds(5)).value_or(-1), 128 + SIGKILL);
  const Csv c = read_recording(csv);
  EXPECT_NE(c.header.find(",seq"), std::string::npos) << c.header;
  EXPECT_TRUE(c.ends_with_newline);  // no torn last line
  EXPECT_EQ(c.bad_lines, 0u);
  EXPECT_GT(c.seq.size(), 100u);
  EXPECT_EQ(seq_gaps(c.seq), 0u);
  std::printf("killed recorder: %zu complete lines, seq %llu..%llu, no gap\n", c.seq.size(),
              static_cast<unsigned long long>(c.seq.empty() ? 0 : c.seq.front()),
              static_cast<unsigned long long>(c.seq.empty() ? 0 : c.seq.back()));
  ::unlink(csv.c_str());
}

}  // namespace
}  // namespace hexapod::system_test
