// Waiting for a robot to come to rest: the stand-up has no "done" signal (GaitState is in step 1
// from the accepted STAND on), so a test that needs the robot still waits until its joint
// positions stop changing, instead of sleeping for a motion's assumed length.
#pragma once

#include <chrono>
#include <cmath>
#include <optional>
#include <thread>
#include <vector>

namespace hexapod::test {

// Polls next_positions (the newest joint positions, rad, or nullopt when no new sample came)
// until every joint stayed within tol_rad of one reference for `quiet`, at most `timeout`.
// Returns whether the joints came to rest.
template <class NextPositions>
bool wait_until_still(NextPositions next_positions, double tol_rad, std::chrono::milliseconds quiet,
                      std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  std::vector<double> reference;
  auto since = Clock::now();
  while (Clock::now() < deadline) {
    if (std::optional<std::vector<double>> q = next_positions()) {
      bool moved = q->size() != reference.size();
      for (std::size_t k = 0; !moved && k < q->size(); ++k) moved = std::abs((*q)[k] - reference[k]) > tol_rad;
      if (moved) {
        reference = *q;
        since = Clock::now();
      } else if (Clock::now() - since >= quiet) {
        return true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// The same on a joint-state reader (anything with take_latest(JointState&), JointState having
// position()): the newest sample's positions each poll.
template <class JointState, class Reader>
bool wait_until_joints_still(Reader& states, double tol_rad, std::chrono::milliseconds quiet,
                             std::chrono::milliseconds timeout) {
  return wait_until_still(
      [&]() -> std::optional<std::vector<double>> {
        JointState js;
        std::optional<std::vector<double>> q;
        while (states.take_latest(js)) q = js.position();
        return q;
      },
      tol_rad, quiet, timeout);
}

}  // namespace hexapod::test
