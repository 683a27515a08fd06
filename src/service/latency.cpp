#include "hexapod/service/latency.hpp"

#include <algorithm>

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
  const auto need = static_cast<std::uint64_t>(p / 100.0 * static_cast<double>(count_));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < histogram_.size(); ++i) {
    seen += histogram_[i];
    if (seen > need) return static_cast<double>(i) + 0.5;
  }
  return static_cast<double>(histogram_.size());
}

}  // namespace hexapod::service
