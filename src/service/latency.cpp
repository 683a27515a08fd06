#include "hexapod/service/latency.hpp"

#include <algorithm>

#include "hexapod/core/percentile.hpp"

namespace hexapod::service {

bool LatencyTracker::answered(std::uint64_t seq, std::int64_t t_ns) {
  const Entry& e = sent_[seq % sent_.size()];
  if (seq == 0 || e.seq != seq) return false;
  const double us = 1e-3 * static_cast<double>(t_ns - e.t_ns);
  if (us < 0.0) return false;
  ++histogram_[std::min<std::size_t>(static_cast<std::size_t>(us), histogram_.size() - 1)];
  max_us_ = std::max(max_us_, us);
  ++count_;
  return true;
}

double LatencyTracker::percentile_us(double p) const {
  if (count_ == 0) return 0.0;
  return static_cast<double>(percentile_bin(histogram_, count_, p / 100.0)) + 0.5;  // the bin's middle
}

}  // namespace hexapod::service
