// How a service runs on its machine: scheduling, CPUs, locked and pre-faulted memory, applied in
// main() before the DDS participant exists so its receive and event threads inherit them
// (docs/stalls.md measures what each one buys).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexapod/dds/event_log.hpp"

namespace hexapod::service {

struct RealtimeOptions {
  int priority = -1;        // SCHED_FIFO priority; -1: the service's default (tried, degrades); 0: SCHED_OTHER
  std::string cpus;         // "0", "1,3", "0-2": the CPUs every thread may run on; empty: all
  bool lock_memory = false; // mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT), and freed memory kept (no trim, no mmap)
  int prefault_kib = 0;     // stack and heap touched at start so the loop takes no page fault on them
  std::string event_log;    // JSON lines of deadline misses, overruns, late wake-ups (dds/event_log.hpp)
};

// Adds --rt-priority --cpus --mlockall --prefault-kib --event-log.
void add_realtime_options(CLI::App& app, RealtimeOptions& o);
// Throws CLI::ValidationError for a --cpus list that cannot be parsed (a usage error, exit 64).
void check_realtime_options(const RealtimeOptions& o);

// "1,3-4" -> {1, 3, 4}. Throws std::invalid_argument saying what is wrong (bad number, a CPU this
// machine does not have, an empty or reversed range).
std::vector<int> parse_cpu_list(const std::string& text);

// Whether mlockall(MCL_CURRENT | MCL_FUTURE) can hold whatever the process maps later: the
// locked-memory limit is unlimited, or the process has CAP_IPC_LOCK. Otherwise a later allocation
// past the limit would fail (a crash, not a slow page); *why says which limit and the fix.
bool can_lock_all_memory(std::string* why);

// The process's memory locked in RAM now, KiB (Locked: of /proc/self/smaps_rollup, resident pages
// of locked mappings); -1 when it cannot be read.
long locked_kib();

// What apply_realtime() got: the scheduling and CPUs actually in force.
struct RealtimeState {
  std::string sched;        // "SCHED_FIFO 50" or "SCHED_OTHER"
  std::vector<int> cpus;    // the affinity mask after apply
  bool memory_locked = false;
  std::string cpus_json() const;
};

// Applies o to the calling thread (threads it creates later inherit it). default_priority is the
// service's own (-1 in o); a default refused by the OS degrades to SCHED_OTHER, an explicit
// --rt-priority, --cpus or --mlockall that cannot be had throws std::runtime_error with the cause
// and the fix. allow_realtime false (lockstep) keeps SCHED_OTHER unless --rt-priority asks.
RealtimeState apply_realtime(const RealtimeOptions& o, int default_priority, bool allow_realtime = true);

// A service's start: apply_realtime(), its state logged, and the --event-log opened with its first
// line written (std::runtime_error when it cannot be written). The log lives as long as this.
struct RealtimeSetup {
  RealtimeState state;
  std::unique_ptr<dds::EventLog> events;  // null without --event-log
};
RealtimeSetup setup_realtime(const RealtimeOptions& o, const char* service, double period_ms, int default_priority,
                             bool allow_realtime);

}  // namespace hexapod::service
