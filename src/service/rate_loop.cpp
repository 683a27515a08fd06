#include "hexapod/service/rate_loop.hpp"

#include <algorithm>
#include <thread>

#include "hexapod/core/percentile.hpp"

namespace hexapod::service {

namespace {
// steady_clock is CLOCK_MONOTONIC on Linux: the clock every process's event log and the stall probe share.
std::int64_t ns(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
}  // namespace

RateLoop::RateLoop(std::chrono::nanoseconds period) : period_(period), next_(Clock::now()), cycle_start_(next_) {}

void RateLoop::wait() {
  next_ += period_;
  const auto now = Clock::now();
  if (next_ < now) next_ = now;  // overran: no catch-up burst
  std::this_thread::sleep_until(next_);
  cycle_start_ = Clock::now();
  const double late_ms = std::chrono::duration<double, std::milli>(cycle_start_ - next_).count();
  wake_late_max_ms_ = std::max(wake_late_max_ms_, late_ms);
  if (late_ms > std::chrono::duration<double, std::milli>(period_).count()) {
    ++wakes_late_;
    if (events_ != nullptr) events_->record("late_wake", "", ns(next_), ns(cycle_start_));
  }
}

void RateLoop::work_done() {
  const auto end = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(end - cycle_start_).count();
  ++cycles_;
  if (ms > std::chrono::duration<double, std::milli>(period_).count()) {
    ++overruns_;
    if (events_ != nullptr) events_->record("overrun", "", ns(cycle_start_), ns(end));
  }
  sum_ms_ += ms;
  max_ms_ = std::max(max_ms_, ms);
  ++histogram_[std::min<std::size_t>(static_cast<std::size_t>(ms / bin_ms()), histogram_.size() - 1)];
}

CycleStats RateLoop::stats() const {
  CycleStats s;
  s.cycles = cycles_;
  s.overruns = overruns_;
  s.mean_ms = cycles_ > 0 ? sum_ms_ / static_cast<double>(cycles_) : 0.0;
  s.max_ms = max_ms_;
  s.wake_late_max_ms = wake_late_max_ms_;
  s.wakes_late_over_period = wakes_late_;
  if (cycles_ > 0) {
    // The bin's upper edge. The last bin holds every overrun: past it the p99 is only known to be
    // at most the max.
    const std::size_t i = percentile_bin(histogram_, cycles_, 0.99);
    s.p99_ms = i + 1 < histogram_.size() ? bin_ms() * static_cast<double>(i + 1) : max_ms_;
  }
  return s;
}


}  // namespace hexapod::service
