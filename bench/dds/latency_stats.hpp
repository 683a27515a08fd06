// Round-trip timing shared by the DDS benchmarks (plain ping-pong here, the full control loop
// beside it): record durations, then p50 / p99 / max in microseconds, nearest-rank percentiles.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hexapod/core/percentile.hpp"

namespace hexapod::bench {

struct LatencySummary {
  std::size_t count = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
};

// Nearest-rank percentile (q in (0, 1]) of an ascending, non-empty vector of nanoseconds, in us.
inline double percentile_us(const std::vector<std::int64_t>& sorted_ns, double q) {
  return static_cast<double>(percentile_of_sorted(sorted_ns, q)) / 1000.0;
}

class LatencyRecorder {
 public:
  // Reserves room for `capacity` samples so that add() does not allocate while measuring.
  explicit LatencyRecorder(std::size_t capacity) { samples_ns_.reserve(capacity); }

  void add(std::chrono::nanoseconds d) { samples_ns_.push_back(d.count()); }
  std::size_t size() const { return samples_ns_.size(); }

  LatencySummary summary() const {
    LatencySummary s;
    s.count = samples_ns_.size();
    if (samples_ns_.empty()) return s;
    std::vector<std::int64_t> sorted = samples_ns_;
    std::sort(sorted.begin(), sorted.end());
    s.p50_us = percentile_us(sorted, 0.50);
    s.p99_us = percentile_us(sorted, 0.99);
    s.max_us = static_cast<double>(sorted.back()) / 1000.0;
    double sum = 0.0;
    for (auto v : sorted) sum += static_cast<double>(v);
    s.mean_us = sum / static_cast<double>(sorted.size()) / 1000.0;
    return s;
  }

 private:
  std::vector<std::int64_t> samples_ns_;
};

// One line per case, the same columns for every benchmark so results can be compared:
//   <name>  n=<count>  lost=<lost>  p50=<us>  p99=<us>  max=<us>  mean=<us>  (us)
inline void print_summary(std::FILE* out, const std::string& name, const LatencySummary& s, std::size_t lost) {
  std::fprintf(out, "%-40s n=%zu lost=%zu p50=%.1f p99=%.1f max=%.1f mean=%.1f (us)\n", name.c_str(), s.count, lost,
               s.p50_us, s.p99_us, s.max_us, s.mean_us);
}

// Same, as one JSON object per line.
inline void print_summary_json(std::FILE* out, const std::string& name, const LatencySummary& s, std::size_t lost) {
  std::fprintf(out,
               "{\"case\":\"%s\",\"n\":%zu,\"lost\":%zu,\"p50_us\":%.1f,\"p99_us\":%.1f,\"max_us\":%.1f,\"mean_us\":%.1f}\n",
               name.c_str(), s.count, lost, s.p50_us, s.p99_us, s.max_us, s.mean_us);
}

}  // namespace hexapod::bench
