// Waiting in tests. A test waits on the condition it needs, with a deadline: wait_until(pred,
// timeout) polls pred until it holds or the deadline passes. A fixed sleep that assumes a state
// ("sleep 300 ms, then the control has noticed") is too short on a loaded 2-core machine and too
// long everywhere else; a generous deadline costs nothing when the state comes early.
// hold_for(d) is the one fixed sleep left, and its name says why: the test checks that NOTHING
// happens during the interval (no joint moves, a watchdog fires by time), so the time is the point.
#pragma once

#include <chrono>
#include <thread>

namespace hexapod::test {

// Polls pred every `poll` until it returns true or `timeout` has passed; returns pred's last
// value (so a condition that becomes true exactly at the deadline still counts).
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout,
                std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (pred()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return static_cast<bool>(pred());
    std::this_thread::sleep_for(poll);
  }
}

// A fixed interval during which the test expects nothing to happen (or lets time itself pass,
// e.g. a silence that must trip a watchdog). Not for waiting on a state: use wait_until.
inline void hold_for(std::chrono::milliseconds d) { std::this_thread::sleep_for(d); }

}  // namespace hexapod::test
