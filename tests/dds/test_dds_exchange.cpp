// Real Fast DDS participants in separate processes: dds_test_peer publishes each of our types
// through the real profiles, this process receives them. Loopback participant profile (UDP on
// 127.0.0.1, no SHM files) and a random domain per test process.
#include <signal.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/waiter.hpp"
#include "process.hpp"
#include "sample_data.hpp"
#include "wait.hpp"

namespace {

using namespace std::chrono_literals;
namespace hd = hexapod::dds;
using hexapod::test::wait_until;
using hd::test::Child;
using hd::test::TopicOf;

struct Peer {
  std::uint32_t domain;
  std::string ns = "hexapod";
};

std::vector<std::string> peer_args(const Peer& p, const std::string& topic, int count, int period_ms, int linger_ms) {
  return {DDS_TEST_PEER,          HEXAPOD_DEFAULT_QOS_FILE, std::to_string(p.domain), p.ns, topic,
          std::to_string(count),  std::to_string(period_ms), std::to_string(linger_ms)};
}

hd::ContextOptions options_for(const Peer& p) {
  hd::ContextOptions o;
  o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  o.participant_profile = std::string(hd::profiles::kParticipantLoopback);
  o.domain_id = p.domain;
  o.ros_namespace = p.ns;
  return o;
}

std::string peer_topic(std::string_view name) { return name.front() == '/' ? std::string(name.substr(1)) : std::string(name); }

// Receives what the peer publishes (count samples, 10 ms apart) and checks each one is exactly
// the sample it stands for; returns how many arrived.
template <class T>
std::vector<int> exchange(int count) {
  const Peer peer{hd::test::random_domain()};
  hd::Context context(options_for(peer));
  auto reader = context.create_reader<T>(TopicOf<T>::name, TopicOf<T>::profile.reader);
  hd::Waiter waiter;
  waiter.attach(reader);
  auto args = peer_args(peer, peer_topic(TopicOf<T>::name), count, 10, 300);
  args.push_back("go-on-sigusr1");
  Child child(args, hd::test::temp_path("peer.err"));
  // The peer starts once this reader has matched its writer, so every sample can arrive.
  EXPECT_TRUE(reader.wait_for_writers(1, std::chrono::milliseconds(10000))) << child.stderr_text();
  child.signal(SIGUSR1);
  std::vector<int> received;
  std::vector<hd::Sample<T>> samples;
  const auto end = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < end && (received.empty() || received.back() < count - 1)) {
    if (waiter.wait(100ms) != hd::WaitResult::kData) continue;
    samples.clear();
    reader.take_all(samples);
    for (const auto& s : samples) {
      const int i = hd::test::index_of(s.data.header());
      EXPECT_EQ(s.data, hd::test::make_sample<T>(i)) << "sample " << i;
      received.push_back(i);
    }
  }
  EXPECT_EQ(child.wait(10s), 0) << child.stderr_text();
  return received;
}

template <class T>
void expect_stream(int count) {
  const auto received = exchange<T>(count);
  ASSERT_FALSE(received.empty()) << "nothing received on " << TopicOf<T>::name;
  // In order, no duplicates, and the last one always arrives (keep-last 1 keeps the newest).
  for (std::size_t k = 1; k < received.size(); ++k) EXPECT_LT(received[k - 1], received[k]);
  EXPECT_EQ(received.back(), count - 1);
}

TEST(Exchange, JointState) { expect_stream<sensor_msgs::msg::JointState>(20); }
TEST(Exchange, Imu) { expect_stream<sensor_msgs::msg::Imu>(20); }
TEST(Exchange, JointCommand) { expect_stream<hexapod_msgs::msg::JointCommand>(20); }
TEST(Exchange, StabilityState) { expect_stream<hexapod_msgs::msg::StabilityState>(20); }
TEST(Exchange, GaitCommand) { expect_stream<hexapod_msgs::msg::GaitCommand>(5); }
TEST(Exchange, GaitState) { expect_stream<hexapod_msgs::msg::GaitState>(5); }
TEST(Exchange, DiagnosticArray) { expect_stream<diagnostic_msgs::msg::DiagnosticArray>(5); }

TEST(Exchange, ReliableSlowStreamLosesNothing) {
  // Gait commands 10 ms apart are far slower than delivery: every one must arrive.
  const auto received = exchange<hexapod_msgs::msg::GaitCommand>(10);
  std::vector<int> all;
  for (int i = 0; i < 10; ++i) all.push_back(i);
  EXPECT_EQ(received, all);
}

TEST(Exchange, LateJoinerGetsTheLastGaitCommand) {
  // The peer publishes 3 commands to a first reader, then lingers; a reader created afterwards
  // still gets the last one (reliable + transient local + keep last 1).
  const Peer peer{hd::test::random_domain()};
  hd::Context context(options_for(peer));
  using Cmd = hexapod_msgs::msg::GaitCommand;
  auto first = context.create_reader<Cmd>(hd::topics::kGaitCommand, hd::profiles::kGaitCommand.reader);
  Child child(peer_args(peer, "gait_command", 3, 10, 3000), hd::test::temp_path("peer.err"));
  Cmd cmd;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < end && cmd.command_id() != 2) {
    first.take_latest(cmd);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(cmd.command_id(), 2u);
  auto late = context.create_reader<Cmd>(hd::topics::kGaitCommand, hd::profiles::kGaitCommand.reader);
  hd::Waiter waiter;
  waiter.attach(late);
  ASSERT_EQ(waiter.wait(5s), hd::WaitResult::kData);
  std::vector<hd::Sample<Cmd>> got;
  late.take_all(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data, hd::test::make_sample<Cmd>(2));
}

TEST(Exchange, NamespacesDoNotCrossTalk) {
  Peer peer{hd::test::random_domain(), "robot_b"};
  Peer other = peer;
  other.ns = "robot_a";
  hd::Context context_b(options_for(peer));
  hd::Context context_a(options_for(other));
  using Js = sensor_msgs::msg::JointState;
  auto reader_b = context_b.create_reader<Js>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader);
  auto reader_a = context_a.create_reader<Js>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader);
  Child child(peer_args(peer, "joint_states", 20, 10, 100), hd::test::temp_path("peer.err"));
  ASSERT_EQ(child.wait(15s), 0) << child.stderr_text();
  std::vector<hd::Sample<Js>> samples;
  EXPECT_GT(reader_b.take_all(samples), 0u);
  samples.clear();
  EXPECT_EQ(reader_a.take_all(samples), 0u);
  EXPECT_EQ(reader_a.status().matched_writers, 0);
}

TEST(Deadline, MissIsReportedWithinTwoPeriodsAfterThePublisherStops) {
  const Peer peer{hd::test::random_domain()};
  hd::Context context(options_for(peer));
  using Js = sensor_msgs::msg::JointState;
  std::atomic<std::int64_t> first_miss_ns{0};
  hd::ReaderCallbacks callbacks;
  callbacks.on_deadline_missed = [&](std::uint64_t) {
    std::int64_t expected = 0;
    first_miss_ns.compare_exchange_strong(expected, std::chrono::steady_clock::now().time_since_epoch().count());
  };
  auto reader = context.create_reader<Js>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader, callbacks);
  hd::Waiter waiter;
  waiter.attach(reader);
  // 50 samples one loop period apart (1 s), then the writer stays alive but silent for 1 s.
  const int period_ms = static_cast<int>(hd::kDefaultLoopPeriod.count());
  Child child(peer_args(peer, "joint_states", 50, period_ms, 1000), hd::test::temp_path("peer.err"));
  Js sample;
  std::int64_t last_ns = 0, max_gap_ns = 0;  // the largest gap between two samples taken
  int last_index = -1;
  const auto end = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < end && last_index < 49) {
    if (waiter.wait(100ms) == hd::WaitResult::kData && reader.take_latest(sample)) {
      last_index = hd::test::index_of(sample.header());
      const std::int64_t now_ns = std::chrono::steady_clock::now().time_since_epoch().count();
      if (last_index > 0 && last_ns > 0) max_gap_ns = std::max(max_gap_ns, now_ns - last_ns);
      last_ns = now_ns;
      if (last_index == 0) first_miss_ns = 0;  // misses before the stream started do not count
    }
  }
  ASSERT_EQ(last_index, 49);
  const auto requested = 3 * hd::kDefaultLoopPeriod;  // sensor_stream_reader deadline
  // A miss while the samples flowed is a fault of the deadline only if no sample was late: on a
  // loaded machine the writer's process can stall past the deadline (seen once under ctest -j2),
  // and then the miss is right. Fast DDS arms the timer to whole ms, so 1 ms less counts as late.
  if (first_miss_ns.load() != 0) {
    EXPECT_GE(std::chrono::nanoseconds(max_gap_ns), requested - 1ms)
        << "deadline missed while samples flowed every period (largest gap " << max_gap_ns / 1000 << " us)";
    first_miss_ns = 0;  // the miss after the stop is the one timed below
  }
  // The miss's timing is checked below against the last sample; here only that it came.
  ASSERT_TRUE(wait_until([&] { return first_miss_ns.load() != 0; }, 10s, 5ms))
      << "no deadline miss reported within 10 s of the publisher's last sample";
  ASSERT_NE(first_miss_ns.load(), 0) << "no deadline miss reported after the publisher stopped";
  const auto delay = std::chrono::nanoseconds(first_miss_ns.load() - last_ns);
  EXPECT_LE(delay, 2 * requested) << "miss reported " << delay.count() / 1000 << " us after the last sample";
  EXPECT_GE(reader.status().deadline_missed, 1u);
  EXPECT_EQ(child.wait(10s), 0) << child.stderr_text();
}

TEST(Errors, PeerWithMissingQosFileExitsNonZeroNamingIt) {
  std::vector<std::string> args = peer_args(Peer{hd::test::random_domain()}, "imu", 1, 10, 0);
  args[1] = "/nonexistent/qos.xml";
  Child child(args, hd::test::temp_path("peer.err"));
  EXPECT_EQ(child.wait(10s), 1);
  EXPECT_NE(child.stderr_text().find("'/nonexistent/qos.xml' does not exist"), std::string::npos) << child.stderr_text();
}

TEST(Errors, PeerWithMalformedQosFileExitsNonZeroWithTheLine) {
  const std::string path = hd::test::temp_path("bad_qos.xml");
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<dds>\n<profiles>\n</dds>\n";  // <profiles> (line 3) never closed
  std::vector<std::string> args = peer_args(Peer{hd::test::random_domain()}, "imu", 1, 10, 0);
  args[1] = path;
  Child child(args, hd::test::temp_path("peer.err"));
  EXPECT_EQ(child.wait(10s), 1);
  EXPECT_NE(child.stderr_text().find("not well-formed XML: line 3"), std::string::npos) << child.stderr_text();
  ::unlink(path.c_str());
}

}  // namespace
