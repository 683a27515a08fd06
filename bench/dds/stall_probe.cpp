// hexapod_stall_probe: when this machine keeps a real-time thread from running. One thread per CPU,
// pinned, at SCHED_FIFO above the services, sleeps to absolute times a period apart; a wake-up
// later than the threshold is a stall of that CPU over [planned, actual] (CLOCK_MONOTONIC, the
// clock of the services' --event-log). bench/dds/attribute_misses.py matches the two.
// A stall that starts and ends between two wake-ups is not seen: the period bounds what escapes.
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexapod/service/realtime.hpp"

namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) { return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)}; }

struct Stall {
  std::int64_t from_ns, to_ns;
};

struct Probe {
  int cpu = 0;
  std::vector<Stall> stalls;
  std::uint64_t wakes = 0, dropped = 0;
  std::int64_t max_late_ns = 0;
  std::array<std::uint64_t, 4> over{};  // wake-ups later than 0.5, 1, 2, 4 ms
  std::string error;
  bool normal = false;  // ran at SCHED_OTHER: SCHED_FIFO refused and --allow-normal given
};

constexpr std::array<std::int64_t, 4> kOver = {500'000, 1'000'000, 2'000'000, 4'000'000};

void run_probe(Probe& p, int priority, bool allow_normal, std::int64_t period_ns, std::int64_t threshold_ns, std::int64_t end_ns,
               const std::atomic<bool>& stop) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(p.cpu, &set);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0) {
    p.error = "cannot pin to CPU " + std::to_string(p.cpu) + ": " + std::strerror(rc);
    return;
  }
  if (priority > 0) {
    sched_param sp{};
    sp.sched_priority = priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0) {
      if (!allow_normal) {
        p.error = "SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(rc) +
                  " (run as root or with CAP_SYS_NICE, or --priority 0, or --allow-normal)";
        return;
      }
      p.normal = true;
    }
  }
  std::int64_t next = now_ns() + period_ns;
  while (!stop.load(std::memory_order_relaxed) && next < end_ns) {
    const timespec t = to_timespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {}
    const std::int64_t woke = now_ns();
    const std::int64_t late = woke - next;
    ++p.wakes;
    p.max_late_ns = std::max(p.max_late_ns, late);
    for (std::size_t k = 0; k < kOver.size(); ++k) p.over[k] += late > kOver[k];
    if (late > threshold_ns) {
      if (p.stalls.size() < p.stalls.capacity()) p.stalls.push_back({next, woke});
      else ++p.dropped;
    }
    next += period_ns;
    if (next <= woke) next = woke + period_ns;  // the wake-ups a stall swallowed are inside its span
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexapod_stall_probe: records every stall of this machine's CPUs as a real-time thread sees it: a\n"
               "SCHED_FIFO thread per CPU sleeps to absolute times --period-us apart, and each wake-up later than\n"
               "--threshold-us is written with its CLOCK_MONOTONIC span, for bench/dds/attribute_misses.py."};
  double duration = 60.0;
  int period_us = 1000, threshold_us = 500, priority = 90;
  std::string cpus, out;
  bool lock = true, allow_normal = false;
  app.add_option("--duration", duration, "s to run (SIGINT/SIGTERM stop it sooner)")->capture_default_str()->check(CLI::Range(0.01, 86400.0));
  app.add_option("--period-us", period_us, "Wake-up period, us: a stall shorter than this can fall between two wake-ups unseen")
      ->capture_default_str()->check(CLI::Range(50, 1'000'000));
  app.add_option("--threshold-us", threshold_us, "A wake-up this much later than planned is a stall, us")->capture_default_str()->check(CLI::Range(1, 10'000'000));
  app.add_option("--priority", priority, "SCHED_FIFO priority, above the services' 49-50; 0: normal scheduling")->capture_default_str()->check(CLI::Range(0, 99));
  app.add_option("--cpus", cpus, "CPUs to probe, e.g. 0,1 [default: every CPU this process may use]");
  app.add_option("--out", out, "JSON lines: a start line, one line per stall, an end line with counts")->required();
  app.add_flag("--allow-normal", allow_normal, "Where SCHED_FIFO is refused, probe at normal scheduling (then it also sees "
                                               "contention, not only the machine); the output's sched says which");
  app.add_flag("!--no-mlockall", lock, "Do not lock memory (a page fault of the probe's own would count as a stall)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 64;
  }
  std::vector<int> cpu_list;
  try {
    if (!cpus.empty()) {
      cpu_list = hexapod::service::parse_cpu_list(cpus);
    } else {
      cpu_set_t set;
      CPU_ZERO(&set);
      sched_getaffinity(0, sizeof set, &set);
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpu_list.push_back(c);
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hexapod_stall_probe: --cpus: %s\n", e.what());
    return 64;
  }
  std::FILE* f = std::fopen(out.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "hexapod_stall_probe: cannot write %s: %s\n", out.c_str(), std::strerror(errno));
    return 2;
  }
  if (lock) {
    std::string why;
    const bool can = hexapod::service::can_lock_all_memory(&why);
    if (can && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) why = std::string("mlockall: ") + std::strerror(errno);
    if (!can || !why.empty()) {
      if (!allow_normal) {
        std::fprintf(stderr, "hexapod_stall_probe: cannot lock memory: %s (or --no-mlockall)\n", why.c_str());
        return 2;
      }
      std::fprintf(stderr, "hexapod_stall_probe: memory not locked: %s\n", why.c_str());
    }
  }
  // SIGINT/SIGTERM are taken by this thread only; the probes never see them.
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  const std::int64_t period_ns = static_cast<std::int64_t>(period_us) * 1000, threshold_ns = static_cast<std::int64_t>(threshold_us) * 1000;
  std::vector<Probe> probes(cpu_list.size());
  for (std::size_t k = 0; k < probes.size(); ++k) {
    probes[k].cpu = cpu_list[k];
    probes[k].stalls.reserve(100'000);  // before the run: no allocation, no fault in the loop
  }
  std::atomic<bool> stop{false};
  const std::int64_t start = now_ns(), end = start + static_cast<std::int64_t>(duration * 1e9);
  std::vector<std::thread> threads;
  for (auto& p : probes) threads.emplace_back(run_probe, std::ref(p), priority, allow_normal, period_ns, threshold_ns, end, std::cref(stop));
  bool interrupted = false;
  for (;;) {
    const std::int64_t left = end - now_ns();
    if (left <= 0) break;
    const timespec wait = to_timespec(std::min<std::int64_t>(left, 100'000'000));
    const int sig = sigtimedwait(&sigs, nullptr, &wait);
    if (sig == SIGINT || sig == SIGTERM) {
      interrupted = true;
      break;
    }
    if (std::any_of(probes.begin(), probes.end(), [](const Probe& p) { return !p.error.empty(); })) break;
  }
  stop = true;
  for (auto& t : threads) t.join();
  const std::int64_t stopped = now_ns();

  int rc = interrupted ? 130 : 0;
  std::string cpus_json;
  for (const auto& p : probes) cpus_json += (cpus_json.empty() ? "" : ",") + std::to_string(p.cpu);
  const bool normal = std::any_of(probes.begin(), probes.end(), [](const Probe& p) { return p.normal; });
  const std::string sched = priority == 0 ? "SCHED_OTHER"
                            : normal     ? "SCHED_OTHER (SCHED_FIFO " + std::to_string(priority) + " refused)"
                                         : "SCHED_FIFO " + std::to_string(priority);
  if (normal) std::fprintf(stderr, "hexapod_stall_probe: %s: it sees the CPUs' contention too, not only the machine\n", sched.c_str());
  std::fprintf(f, "{\"event\":\"start\",\"t_ns\":%lld,\"period_us\":%d,\"threshold_us\":%d,\"cpus\":[%s],\"sched\":\"%s\"}\n",
               static_cast<long long>(start), period_us, threshold_us, cpus_json.c_str(), sched.c_str());
  for (const auto& p : probes)
    for (const auto& s : p.stalls)
      std::fprintf(f, "{\"event\":\"stall\",\"cpu\":%d,\"from_ns\":%lld,\"to_ns\":%lld}\n", p.cpu, static_cast<long long>(s.from_ns),
                   static_cast<long long>(s.to_ns));
  for (const auto& p : probes) {
    if (!p.error.empty()) {
      std::fprintf(stderr, "hexapod_stall_probe: %s\n", p.error.c_str());
      rc = 2;
    }
    std::fprintf(f, "{\"event\":\"cpu\",\"cpu\":%d,\"wakes\":%llu,\"max_late_us\":%.1f,\"over_500us\":%llu,\"over_1ms\":%llu,"
                 "\"over_2ms\":%llu,\"over_4ms\":%llu,\"stalls\":%zu,\"dropped\":%llu}\n",
                 p.cpu, static_cast<unsigned long long>(p.wakes), 1e-3 * static_cast<double>(p.max_late_ns),
                 static_cast<unsigned long long>(p.over[0]), static_cast<unsigned long long>(p.over[1]),
                 static_cast<unsigned long long>(p.over[2]), static_cast<unsigned long long>(p.over[3]), p.stalls.size(),
                 static_cast<unsigned long long>(p.dropped));
    std::printf("cpu %d: %llu wake-ups, %zu stalls over %d us, max %.1f us late\n", p.cpu, static_cast<unsigned long long>(p.wakes),
                p.stalls.size(), threshold_us, 1e-3 * static_cast<double>(p.max_late_ns));
  }
  std::fprintf(f, "{\"event\":\"end\",\"t_ns\":%lld}\n", static_cast<long long>(stopped));
  if (std::fclose(f) != 0) {
    std::fprintf(stderr, "hexapod_stall_probe: writing %s failed\n", out.c_str());
    return 2;
  }
  return rc;
}
