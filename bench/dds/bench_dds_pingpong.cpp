// Plain Fast DDS ping-pong between two processes, with the payloads of the control loop: a
// sensor_msgs/JointState of 18 joints and a hexapod_msgs/JointCommand of 18 positions, on the
// project's own profiles (sensor_stream / command_stream, best effort, keep last 1).
//
//   bench_dds_pingpong [--round-trips N] [--warmup N] [--interval-us N]
//                      [--participant default|loopback] [--domain D] [--qos FILE] [--json]
//
// --interval-us paces the pings (one every N us, like the control loop's period) instead of
// sending the next at once: both processes then sleep between round trips, as the loop's do.
//
// The ping process times write -> reply received on the steady clock; it starts the pong process
// (itself with --pong) for each case. Cases: JointState -> JointState, JointCommand ->
// JointCommand, and JointState -> JointCommand (the loop's shape without the control tick).
// A reply that does not come within 1 s counts as lost, and the round trip is skipped.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "hexapod/core/paths.hpp"
#include "hexapod/dds/context.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/waiter.hpp"
#include "latency_stats.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
namespace hd = hexapod::dds;
using JointState = sensor_msgs::msg::JointState;
using JointCommand = hexapod_msgs::msg::JointCommand;

struct Options {
  int round_trips = 10000;
  int warmup = 500;
  int interval_us = 0;  // 0: back to back
  std::string participant = "default";
  std::uint32_t domain = 0;
  std::string qos = hexapod::data_path("qos/hexapod_qos.xml");
  bool json = false;
  std::string pong_case;  // set in the pong process
};

JointState joint_state() {
  JointState m;
  for (int k = 0; k < 18; ++k) {
    // Names as long as the robot description's ("FR2_femur").
    m.name().push_back("FR" + std::to_string(k % 3 + 1) + "_femur");
    m.position().push_back(0.1 * k);
    m.velocity().push_back(0.0);
    m.effort().push_back(0.0);
  }
  m.header().frame_id("");
  return m;
}

JointCommand joint_command() {
  JointCommand m;
  m.position().assign(18, 0.1);
  return m;
}

// Both carry the round-trip number in header.stamp.sec.
std::int32_t tag_of(const JointState& m) { return m.header().stamp().sec(); }
std::int32_t tag_of(const JointCommand& m) { return m.header().stamp().sec(); }
void set_tag(JointState& m, std::int32_t t) { m.header().stamp().sec(t); }
void set_tag(JointCommand& m, std::int32_t t) { m.header().stamp().sec(t); }
JointState make(JointState*) { return joint_state(); }
JointCommand make(JointCommand*) { return joint_command(); }

hd::ContextOptions context_options(const Options& o) {
  hd::ContextOptions c;
  c.qos_file = o.qos;
  c.participant_profile =
      std::string(o.participant == "loopback" ? hd::profiles::kParticipantLoopback : hd::profiles::kParticipant);
  c.domain_id = o.domain;
  c.ros_namespace = "hexapod_bench";
  return c;
}

template <class Ping>
hd::EndpointProfile profile_of() {
  return std::is_same_v<Ping, JointState> ? hd::profiles::kSensorStream : hd::profiles::kCommandStream;
}

constexpr std::int32_t kStopTag = -1;

// Echo every ping as a Pong with the same tag, until the stop tag or no ping for 5 s; then the
// Context deletes its entities (a killed process would leave /dev/shm files behind).
template <class Ping, class Pong>
int run_pong(const Options& o) {
  hd::Context context(context_options(o));
  auto reader = context.create_reader<Ping>("bench_ping", profile_of<Ping>().reader);
  auto writer = context.create_writer<Pong>("bench_pong", profile_of<Pong>().writer);
  hd::Waiter waiter;
  waiter.attach(reader);
  Ping ping = make(static_cast<Ping*>(nullptr));
  Pong pong = make(static_cast<Pong*>(nullptr));
  while (waiter.wait(5s) == hd::WaitResult::kData) {
    if (!reader.take_latest(ping)) continue;
    if (tag_of(ping) == kStopTag) break;
    set_tag(pong, tag_of(ping));
    writer.write(pong);
  }
  return 0;
}

pid_t spawn_pong(const Options& o, const std::string& name) {
  std::vector<std::string> args = {"/proc/self/exe", "--pong", name, "--domain", std::to_string(o.domain),
                                   "--participant", o.participant, "--qos", o.qos};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    throw hd::DdsError("cannot start the pong process");
  }
  return pid;
}

// Sends the stop tag until the pong process exits (best effort: it may take a few), then reaps it.
template <class Ping>
void stop_pong(hd::Writer<Ping>& writer, Ping& ping, pid_t pid) {
  set_tag(ping, kStopTag);
  for (int i = 0; i < 200; ++i) {
    writer.write(ping);
    std::this_thread::sleep_for(10ms);
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

template <class Ping, class Pong>
int run_ping(const Options& o, const std::string& name) {
  hd::Context context(context_options(o));
  auto writer = context.create_writer<Ping>("bench_ping", profile_of<Ping>().writer);
  auto reader = context.create_reader<Pong>("bench_pong", profile_of<Pong>().reader);
  hd::Waiter waiter;
  waiter.attach(reader);
  const pid_t pid = spawn_pong(o, name);
  if (!writer.wait_for_readers(1, 20s) || !reader.wait_for_writers(1, 20s)) {
    std::fprintf(stderr, "bench_dds_pingpong: the pong process did not match\n");
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return 1;
  }
  Ping ping = make(static_cast<Ping*>(nullptr));
  Pong pong = make(static_cast<Pong*>(nullptr));
  hexapod::bench::LatencyRecorder recorder(static_cast<std::size_t>(o.round_trips));
  std::size_t lost = 0;
  const int total = o.warmup + o.round_trips;
  auto next = std::chrono::steady_clock::now();
  for (int i = 1; i <= total; ++i) {
    if (o.interval_us > 0) {
      next += std::chrono::microseconds(o.interval_us);
      std::this_thread::sleep_until(next);
    }
    set_tag(ping, i);
    const auto t0 = std::chrono::steady_clock::now();
    writer.write(ping);
    bool answered = false;
    while (!answered) {
      if (waiter.wait(1s) != hd::WaitResult::kData) break;
      answered = reader.take_latest(pong) && tag_of(pong) == i;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (!answered) {
      if (i > o.warmup) ++lost;
      continue;
    }
    if (i > o.warmup) recorder.add(t1 - t0);
  }
  stop_pong(writer, ping, pid);
  const auto s = recorder.summary();
  const std::string label = name + " (" + o.participant +
                            (o.interval_us > 0 ? ", every " + std::to_string(o.interval_us) + " us" : std::string()) + ")";
  if (o.json) {
    hexapod::bench::print_summary_json(stdout, label, s, lost);
  } else {
    hexapod::bench::print_summary(stdout, label, s, lost);
  }
  std::fflush(stdout);
  return 0;
}

Options parse(int argc, char** argv) {
  Options o;
  o.domain = hd::domain_id_from_env();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw hd::DdsError("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--round-trips") {
      o.round_trips = std::stoi(value());
    } else if (a == "--warmup") {
      o.warmup = std::stoi(value());
    } else if (a == "--interval-us") {
      o.interval_us = std::stoi(value());
    } else if (a == "--participant") {
      o.participant = value();
      if (o.participant != "default" && o.participant != "loopback") throw hd::DdsError("--participant: default|loopback");
    } else if (a == "--domain") {
      o.domain = hd::parse_domain_id(value());
    } else if (a == "--qos") {
      o.qos = value();
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--pong") {
      o.pong_case = value();
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: %s [--round-trips N] [--warmup N] [--interval-us N (0: back to back)] "
                  "[--participant default|loopback] [--domain D] [--qos FILE] [--json]\n",
                  argv[0]);
      std::exit(0);
    } else {
      throw hd::DdsError("unknown option " + a);
    }
  }
  if (o.round_trips <= 0 || o.warmup < 0 || o.interval_us < 0)
    throw hd::DdsError("--round-trips must be > 0, --warmup and --interval-us >= 0");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    // Each case starts and ends with the stream silent, so the profiles' deadlines are missed
    // there by design; those warnings are not results.
    spdlog::set_level(spdlog::level::err);
    const std::string ss = "joint_state->joint_state";
    const std::string cc = "joint_command->joint_command";
    const std::string sc = "joint_state->joint_command";
    if (!o.pong_case.empty()) {
      if (o.pong_case == ss) return run_pong<JointState, JointState>(o);
      if (o.pong_case == cc) return run_pong<JointCommand, JointCommand>(o);
      if (o.pong_case == sc) return run_pong<JointState, JointCommand>(o);
      throw hd::DdsError("unknown pong case " + o.pong_case);
    }
    int rc = 0;
    rc |= run_ping<JointState, JointState>(o, ss);
    rc |= run_ping<JointCommand, JointCommand>(o, cc);
    rc |= run_ping<JointState, JointCommand>(o, sc);
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dds_pingpong: %s\n", e.what());
    return 1;
  }
}
