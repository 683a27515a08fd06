// wait_until_still (tests/support/settle.hpp) on synthetic joint positions: the robot is at rest
// only after its joints stayed within the tolerance for the quiet interval.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <vector>

#include "settle.hpp"

namespace hexapod::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

TEST(Settle, ARobotThatStopsMovingIsStillAfterTheQuietInterval) {
  const auto t0 = Clock::now();
  // Moves 1 rad/s for 200 ms, then stands.
  auto source = [&]() -> std::optional<std::vector<double>> {
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    return std::vector<double>{t < 0.2 ? t : 0.2, 0.0};
  };
  EXPECT_TRUE(wait_until_still(source, 1e-4, milliseconds(100), milliseconds(5000)));
  EXPECT_GE(Clock::now() - t0, milliseconds(300));  // the motion and then the quiet interval
}

TEST(Settle, ARobotThatKeepsMovingIsNeverStill) {
  const auto t0 = Clock::now();
  auto source = [&]() -> std::optional<std::vector<double>> {
    return std::vector<double>{std::chrono::duration<double>(Clock::now() - t0).count()};
  };
  EXPECT_FALSE(wait_until_still(source, 1e-4, milliseconds(100), milliseconds(400)));
}

TEST(Settle, NoSamplesIsNotRest) {
  auto silent = []() -> std::optional<std::vector<double>> { return std::nullopt; };
  EXPECT_FALSE(wait_until_still(silent, 1e-4, milliseconds(50), milliseconds(200)));
}

}  // namespace
}  // namespace hexapod::test
