// A service's timing events, one JSON line each, for attributing them to machine stalls
// (bench/dds/attribute_misses.py, docs/stalls.md). Each event names the span [from_ns, to_ns] of
// CLOCK_MONOTONIC in which a stall would have to fall to cause it:
//   requested_deadline_missed  no sample for the reader's deadline D: [t - D, t]
//   offered_deadline_missed    this writer wrote nothing for its deadline D: [t - D, t]
//   overrun                    a cycle's work took longer than the period: [start, end]
//   late_wake                  a cycle began more than a period late: [planned, actual]
//   command_lost               commands never arrived, since the one before: [previous, now]
//   write_gap                  two writes of a topic further apart than its deadline: [one, next]
//   input_gap                  joint states reaching the control service over 2 periods apart
//   offered_deadline_early     Fast DDS reported an offered miss before the deadline had passed
//                              (not a miss: listeners.cpp says why): [last write, report]
// The last line, written when the log is destroyed, is {"event":"end","t_ns":...}.
// Thread-safe; lines are written and flushed as they come (events are rare: a line costs a write).
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <string_view>

namespace hexapod::dds {

class EventLog {
 public:
  // Opens (truncates) path; throws std::runtime_error with the reason when it cannot.
  explicit EventLog(const std::string& path);
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  // The first line: who writes, at what period, on which CPUs with which scheduling.
  void start(std::string_view service, double period_ms, std::string_view cpus_json, std::string_view sched);
  void record(std::string_view event, std::string_view topic, std::int64_t from_ns, std::int64_t to_ns,
              std::uint64_t count = 1);
  // {"event":"stop","t_ns":...}: the service's loop has ended; what its peers miss after this is
  // the shutdown, not a fault (the attribution's window ends here).
  void stop();

  static std::int64_t now_ns();  // CLOCK_MONOTONIC, as std::chrono::steady_clock on Linux

 private:
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
};

}  // namespace hexapod::dds
