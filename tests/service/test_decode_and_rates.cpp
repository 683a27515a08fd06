// The services' DDS-side pieces in-process: gait command decoding and the kinds refusals are
// counted by, the rate loop's statistics, the monitor's rates.
#include <algorithm>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "hexapod/service/convert.hpp"
#include "hexapod/service/monitor.hpp"
#include "hexapod/service/rate_loop.hpp"

namespace hexapod::service {
namespace {

TEST(Refusals, DecodingSaysTheKindWithoutParsingTheText) {
  hexapod_msgs::msg::GaitCommand m;
  GaitRequest r;
  Refusal kind = Refusal::kNone;
  m.command(9);
  EXPECT_NE(decode_gait_command(m, r, &kind), "");
  EXPECT_EQ(kind, Refusal::kUnknownCommand);
  m.command(1);
  m.controller(7);
  decode_gait_command(m, r, &kind);
  EXPECT_EQ(kind, Refusal::kUnknownController);
  m.controller(3);
  m.lease_duration(-1.0);
  decode_gait_command(m, r, &kind);
  EXPECT_EQ(kind, Refusal::kLease);
  m.lease_duration(0.0);
  EXPECT_EQ(decode_gait_command(m, r, &kind), "");
  EXPECT_EQ(kind, Refusal::kNone);
  EXPECT_STREQ(to_string(Refusal::kPeriod), "period");
}

// The cycle-time statistics at the real robot's 25 Hz: the p99 is not capped at 20 ms.
TEST(RateLoopStats, P99FollowsThePeriodNotA20msCap) {
  RateLoop loop(std::chrono::milliseconds(40));
  for (int k = 0; k < 5; ++k) {
    loop.wait();
    std::this_thread::sleep_for(std::chrono::milliseconds(25));  // 25 ms of "work": sleep never ends early
    loop.work_done();
  }
  const CycleStats s = loop.stats();
  EXPECT_GE(s.p99_ms, 25.0);
  EXPECT_LE(s.p99_ms, std::max(40.0, s.max_ms));
}

// The monitor's rates over a 5 s window: /diagnostics at 1 Hz viewed every 0.5 s reads 1 Hz,
// not 0 Hz between its samples and 2 Hz at them.
TEST(MonitorRates, AOneHertzTopicReadsOneHertzBetweenItsSamples) {
  MonitorState st;
  for (int k = 1; k <= 40; ++k) {  // 20 s of views
    const double t = 0.5 * k;
    if (k % 2 == 0) ++st.diagnostics.count;
    st.update_rates(t);
    if (t >= 6.0) {
      EXPECT_GE(st.diagnostics.rate_hz, 0.8) << t;
      EXPECT_LE(st.diagnostics.rate_hz, 1.25) << t;
    }
  }
}

}  // namespace
}  // namespace hexapod::service
