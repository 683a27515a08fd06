// A fixed-rate loop clock: sleep_until the next period, overruns counted, cycle times kept for
// statistics, (real-time priority: realtime.hpp).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

#include "hexapod/dds/event_log.hpp"

namespace hexapod::service {

struct CycleStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;  // cycles whose work took longer than the period
  double mean_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  // work time per cycle
  double wake_late_max_ms = 0.0;  // how late the sleep ended, worst cycle (the OS's timer latency)
  std::uint64_t wakes_late_over_period = 0;  // cycles that started more than a period late
};

class RateLoop {
 public:
  explicit RateLoop(std::chrono::nanoseconds period);

  // Sleeps until the next period boundary. If the cycle overran, starts the next one now
  // (no burst of catch-up cycles).
  void wait();
  // Marks the end of this cycle's work (for statistics).
  void work_done();
  CycleStats stats() const;
  std::chrono::nanoseconds period() const { return period_; }

  // Overruns and late wake-ups are also logged with their spans (nullptr: counted only).
  void set_event_log(dds::EventLog* events) { events_ = events; }

 private:
  using Clock = std::chrono::steady_clock;
  std::chrono::nanoseconds period_;
  Clock::time_point next_;
  Clock::time_point cycle_start_;
  std::uint64_t cycles_ = 0, overruns_ = 0;
  double sum_ms_ = 0.0, max_ms_ = 0.0, wake_late_max_ms_ = 0.0;
  std::uint64_t wakes_late_ = 0;
  dds::EventLog* events_ = nullptr;
  // Work time in bins of a 200th of the period (0.1 ms at 50 Hz), so the p99 does not saturate at
  // a slower rate; the last bin holds every cycle of a period or more.
  std::array<std::uint32_t, 200> histogram_{};
  double bin_ms() const { return std::chrono::duration<double, std::milli>(period_).count() / 200.0; }
};

}  // namespace hexapod::service
