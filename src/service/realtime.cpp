#include "hexapod/service/realtime.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

namespace hexapod::service {

void add_realtime_options(CLI::App& app, RealtimeOptions& o) {
  const char* group = "Real-time (docs/stalls.md)";
  app.add_option("--rt-priority", o.priority, "SCHED_FIFO priority 1-99 of every thread, 0: normal scheduling "
                                              "[default: the service's, tried and given up quietly when refused]")
      ->check(CLI::Range(0, 99))->group(group);
  app.add_option("--cpus", o.cpus, "CPUs every thread may run on, e.g. 1 or 0,2-3 [default: all]")->group(group);
  app.add_flag("--mlockall", o.lock_memory, "Lock all memory, present and future, in RAM; freed memory stays with the "
                                            "process (no page faults or trims in the loop)")->group(group);
  app.add_option("--prefault-kib", o.prefault_kib, "Touch this many KiB of stack and of heap at start (with --mlockall)")
      ->check(CLI::Range(0, 1 << 20))->group(group);
  app.add_option("--event-log", o.event_log, "Write every deadline miss, cycle overrun and late wake-up as a JSON line "
                                             "with its CLOCK_MONOTONIC span (bench/dds/attribute_misses.py)")->group(group);
}

void check_realtime_options(const RealtimeOptions& o) {
  if (o.cpus.empty()) return;
  try {
    parse_cpu_list(o.cpus);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--cpus", e.what());
  }
}

std::vector<int> parse_cpu_list(const std::string& text) {
  const long online = sysconf(_SC_NPROCESSORS_CONF);
  std::vector<int> cpus;
  std::size_t i = 0;
  auto number = [&]() {
    std::size_t end = i;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    if (end == i || end - i > 6) throw std::invalid_argument("'" + text + "': expected a CPU number at position " + std::to_string(i + 1));
    const int v = std::stoi(text.substr(i, end - i));
    if (v >= online) throw std::invalid_argument("'" + text + "': CPU " + std::to_string(v) + " does not exist (this machine has 0-" +
                                                 std::to_string(online - 1) + ")");
    i = end;
    return v;
  };
  if (text.empty()) throw std::invalid_argument("empty CPU list");
  while (true) {
    const int first = number();
    int last = first;
    if (i < text.size() && text[i] == '-') {
      ++i;
      last = number();
      if (last < first) throw std::invalid_argument("'" + text + "': range " + std::to_string(first) + "-" + std::to_string(last) + " is reversed");
    }
    for (int c = first; c <= last; ++c) cpus.push_back(c);
    if (i == text.size()) break;
    if (text[i] != ',') throw std::invalid_argument("'" + text + "': unexpected '" + text[i] + "' (use e.g. 0,2-3)");
    ++i;
  }
  return cpus;
}

std::string RealtimeState::cpus_json() const {
  std::string s = "[";
  for (std::size_t k = 0; k < cpus.size(); ++k) s += (k ? "," : "") + std::to_string(cpus[k]);
  return s + "]";
}

bool can_lock_all_memory(std::string* why) {
  rlimit lim{};
  if (getrlimit(RLIMIT_MEMLOCK, &lim) == 0 && lim.rlim_cur == RLIM_INFINITY) return true;
  // CAP_IPC_LOCK (bit 14 of the effective set) lifts the limit.
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) != 0) continue;
    const unsigned long long caps = std::stoull(line.substr(7), nullptr, 16);
    if ((caps >> 14) & 1ULL) return true;
  }
  if (why != nullptr)
    *why = "the locked-memory limit is " + std::to_string(lim.rlim_cur / 1024) +
           " KiB and the process lacks CAP_IPC_LOCK; a service locks 0.4-0.9 GB (docs/stalls.md): raise the limit "
           "(ulimit -l unlimited, LimitMEMLOCK=infinity) or give CAP_IPC_LOCK";
  return false;
}

long locked_kib() {
  // Locked: resident pages of locked mappings. VmLck (/proc/self/status) counts the mappings
  // whole, touched or not, so with MCL_ONFAULT it says nothing about what is held in RAM.
  std::ifstream rollup("/proc/self/smaps_rollup");
  for (std::string line; std::getline(rollup, line);)
    if (line.rfind("Locked:", 0) == 0) return std::stol(line.substr(7));
  return -1;
}

namespace {

[[gnu::noinline]] void touch_stack(int kib) {
  // volatile: the compiler may not drop the writes, so every page of it is faulted in now.
  volatile char buf[64 * 1024];
  for (std::size_t k = 0; k < sizeof buf; k += 4096) buf[k] = 0;
  if (kib > 64) touch_stack(kib - 64);
}

void prefault(int kib) {
  touch_stack(std::min(kib, 2048));  // the main thread's stack is 8 MiB by default
  // With trimming and mmap off (lock_memory) this block returns to the heap, already faulted in.
  auto* heap = static_cast<char*>(std::malloc(static_cast<std::size_t>(kib) * 1024));
  if (heap == nullptr) throw std::runtime_error("--prefault-kib " + std::to_string(kib) + ": out of memory");
  for (std::size_t k = 0; k < static_cast<std::size_t>(kib) * 1024; k += 4096) heap[k] = 0;
  std::free(heap);
}

}  // namespace

RealtimeState apply_realtime(const RealtimeOptions& o, int default_priority, bool allow_realtime) {
  RealtimeState st;
  if (!o.cpus.empty()) {
    const std::vector<int> wanted = parse_cpu_list(o.cpus);
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : wanted) CPU_SET(c, &set);
    if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0)
      throw std::runtime_error("--cpus " + o.cpus + ": " + std::strerror(rc) + " (are these CPUs in this container's cpuset?)");
  }
  if (o.lock_memory) {
    if (std::string why; !can_lock_all_memory(&why)) throw std::runtime_error("--mlockall: " + why);
    // MCL_ONFAULT: a page is locked once touched, not when mapped. Without it every thread's
    // 8 MiB stack and every pool Fast DDS reserves was locked whole (0.4-0.9 GB a service).
    if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0)
      throw std::runtime_error(std::string("--mlockall: ") + std::strerror(errno) +
                               " (raise the locked-memory limit, ulimit -l unlimited, or give CAP_IPC_LOCK)");
    mallopt(M_TRIM_THRESHOLD, -1);
    mallopt(M_MMAP_MAX, 0);
    st.memory_locked = true;
  }
  if (o.prefault_kib > 0) prefault(o.prefault_kib);
  const int priority = o.priority >= 0 ? o.priority : (allow_realtime ? default_priority : 0);
  if (priority > 0) {
    sched_param p{};
    p.sched_priority = priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); rc != 0 && o.priority > 0)
      throw std::runtime_error("--rt-priority " + std::to_string(priority) + ": " + std::strerror(rc) +
                               " (needs root or CAP_SYS_NICE, or an rtprio limit: ulimit -r)");
  }
  int policy = SCHED_OTHER;
  sched_param now{};
  pthread_getschedparam(pthread_self(), &policy, &now);
  st.sched = policy == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(now.sched_priority) : "SCHED_OTHER";
  cpu_set_t got;
  CPU_ZERO(&got);
  pthread_getaffinity_np(pthread_self(), sizeof got, &got);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &got)) st.cpus.push_back(c);
  return st;
}

RealtimeSetup setup_realtime(const RealtimeOptions& o, const char* service, double period_ms, int default_priority,
                             bool allow_realtime) {
  RealtimeSetup s;
  if (!o.event_log.empty()) s.events = std::make_unique<dds::EventLog>(o.event_log);
  s.state = apply_realtime(o, default_priority, allow_realtime);
  spdlog::info("{}: {} on CPUs {}{}", service, s.state.sched, s.state.cpus_json(),
               s.state.memory_locked ? ", memory locked (" + std::to_string(locked_kib()) + " KiB so far)" : "");
  if (s.events) s.events->start(service, period_ms, s.state.cpus_json(), s.state.sched);
  return s;
}

}  // namespace hexapod::service
