// When deadline misses are reported, against real Fast DDS participants: never before the deadline
// has passed. Fast DDS 2.9 arms its deadline timers for the time left truncated to whole
// milliseconds, so untreated a 6 ms requested deadline fired after 5 ms and a 4 ms offered one
// after 3 (docs/stalls.md). Machine noise can only delay a report, never advance it, so these
// bounds hold on a loaded machine too.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/event_log.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace {

using namespace std::chrono_literals;
namespace hd = hexapod::dds;
using hexapod::test::hold_for;

// The sensor stream's profiles at 500 Hz: 4 ms offered, 6 ms requested.
constexpr double kScale = 0.1;
constexpr std::int64_t kOffered = 4'000'000, kRequested = 6'000'000;  // ns

hd::ContextOptions options(std::uint32_t domain, hd::EventLog* log = nullptr) {
  hd::ContextOptions o;
  o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  o.participant_profile = std::string(hd::profiles::kParticipantLoopback);
  o.domain_id = domain;
  o.deadline_scale = kScale;
  o.event_log = log;
  return o;
}

TEST(DeadlineTiming, RequestedMissIsNeverReportedBeforeTheDeadline) {
  const std::uint32_t domain = hd::test::random_domain();
  hd::Context pub(options(domain)), sub(options(domain));
  auto writer = pub.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.writer);
  std::mutex m;
  std::vector<std::int64_t> arrivals, misses;
  hd::Reader<sensor_msgs::msg::JointState>* taker = nullptr;
  sensor_msgs::msg::JointState got;
  hd::ReaderCallbacks cb;
  cb.on_data = [&] {
    const std::int64_t t = hd::EventLog::now_ns();
    std::lock_guard<std::mutex> lock(m);
    if (taker != nullptr && taker->take_latest(got)) arrivals.push_back(t);
  };
  cb.on_deadline_missed = [&](std::uint64_t) {
    std::lock_guard<std::mutex> lock(m);
    misses.push_back(hd::EventLog::now_ns());
  };
  auto reader = sub.create_reader<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader, cb);
  {
    std::lock_guard<std::mutex> lock(m);
    taker = &reader;
  }
  // Both ends: the writer may match the reader before the reader has matched the writer, and
  // until then the reader drops the writer's samples (2 of 5 lost once under ctest -j2).
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));
  // Beside it, this process's own stalls: a thread that wakes every millisecond records each gap
  // between its wake-ups over 5 ms. A report late past the bound fails only when no such stall
  // covers its lateness (a loaded 2-core machine under ctest -j2 delayed one by 42 ms).
  std::atomic<bool> probing{true};
  std::vector<std::pair<std::int64_t, std::int64_t>> stalls;  // [from, to] ns
  std::thread probe([&] {
    std::int64_t last = hd::EventLog::now_ns();
    while (probing.load()) {
      std::this_thread::sleep_for(1ms);
      const std::int64_t t = hd::EventLog::now_ns();
      if (t - last > 5'000'000) stalls.emplace_back(last, t);
      last = t;
    }
  });
  sensor_msgs::msg::JointState js;
  constexpr int kRounds = 5;
  for (int k = 0; k < kRounds; ++k) {
    writer.write(js);
    hold_for(40ms);  // fixed silence: a miss about 6 ms after the sample, then more
  }
  probing = false;
  probe.join();
  // The longest stall of this process overlapping [from, to], ms.
  const auto stalled_ms = [&](std::int64_t from, std::int64_t to) {
    std::int64_t longest = 0;
    for (const auto& [a, b] : stalls)
      if (a < to && b > from) longest = std::max(longest, b - a);
    return 1e-6 * static_cast<double>(longest);
  };
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(arrivals.size(), static_cast<std::size_t>(kRounds));
  for (int k = 0; k < kRounds; ++k) {
    const auto first = std::find_if(misses.begin(), misses.end(), [&](std::int64_t t) { return t > arrivals[k]; });
    ASSERT_NE(first, misses.end()) << "no miss after sample " << k;
    const double after_ms = 1e-6 * static_cast<double>(*first - arrivals[k]);
    // The listener stamps the arrival a few us after Fast DDS sets the deadline: 0.2 ms of slack.
    EXPECT_GE(after_ms, 1e-6 * kRequested - 0.2) << "sample " << k;
    // Still reported within the silence, unless this process stalled for as long as it was late
    // (machine noise delays a report; only an early one is the bug this test is about).
    const double late_ms = after_ms - 1e-6 * kRequested, stall_ms = stalled_ms(arrivals[k], *first);
    if (late_ms >= 30.0) {
      EXPECT_GE(stall_ms, late_ms - 5.0) << "sample " << k << ": " << late_ms << " ms late, no stall to explain it";
    }
    std::printf("sample %d: requested miss %.3f ms after it arrived (deadline %.0f ms); longest stall of this process "
                "meanwhile %.1f ms\n", k, after_ms, 1e-6 * kRequested, stall_ms);
  }
}

TEST(DeadlineTiming, OfferedMissIsCountedOnlyOnceTheDeadlineHasPassed) {
  const std::uint32_t domain = hd::test::random_domain();
  const std::string path = hd::test::temp_path("offered.events");
  std::vector<std::int64_t> writes;
  std::uint64_t missed = 0, early = 0;
  {
    hd::EventLog log(path);
    hd::Context pub(options(domain, &log)), sub(options(domain));
    auto writer = pub.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.writer);
    [[maybe_unused]] auto reader = sub.create_reader<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader);
    ASSERT_TRUE(writer.wait_for_readers(1, 5s));
    const auto before = writer.status().deadline_missed;
    sensor_msgs::msg::JointState js;
    for (int k = 0; k < 5; ++k) {
      writes.push_back(hd::EventLog::now_ns());
      writer.write(js);
      hold_for(30ms);  // fixed silence: every one a real miss, 4 ms after the write or later
    }
    missed = writer.status().deadline_missed - before;
    early = writer.status().deadline_early_reports;
  }
  EXPECT_GE(missed, 5u);  // at least one per silence
  std::ifstream in(path);
  std::size_t counted = 0;
  for (std::string line; std::getline(in, line);) {
    const auto e = nlohmann::json::parse(line);
    if (e["event"] != "offered_deadline_missed") continue;
    const std::int64_t t = e["to_ns"];
    if (t < writes.front()) continue;  // before the first write: the writer's creation
    const std::int64_t last = *std::prev(std::upper_bound(writes.begin(), writes.end(), t));
    EXPECT_GE(t - last, kOffered) << "a miss counted " << 1e-6 * static_cast<double>(t - last) << " ms after a write";
    ++counted;
  }
  EXPECT_GE(counted, 5u);
  std::printf("offered: %llu misses counted, %llu reports before the deadline set apart\n",
              static_cast<unsigned long long>(missed), static_cast<unsigned long long>(early));
}

}  // namespace
