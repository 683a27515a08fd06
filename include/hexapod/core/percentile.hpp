// One percentile rule for the whole project (service summaries, benches, tests): nearest rank,
// the smallest sample with at least a share q of all samples at or below it (rank ceil(q n),
// at least 1). q in (0, 1]: 0.5 is the median of an odd count, 1 the maximum.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hexapod {

inline std::size_t nearest_rank(std::size_t n, double q) {  // 1-based rank; n > 0
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n) - 1e-9));
  return std::clamp<std::size_t>(rank, 1, n);
}

// Of samples sorted ascending (non-empty).
template <class T>
T percentile_of_sorted(const std::vector<T>& sorted, double q) {
  return sorted[nearest_rank(sorted.size(), q) - 1];
}

// Of samples in any order; 0 for none.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return percentile_of_sorted(v, q);
}

// The bin of a histogram (counts per bin, `total` in all) that holds the nearest-rank sample.
template <class Histogram>
std::size_t percentile_bin(const Histogram& histogram, std::uint64_t total, double q) {
  const std::uint64_t rank = nearest_rank(static_cast<std::size_t>(total), q);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < histogram.size(); ++i) {
    seen += histogram[i];
    if (seen >= rank) return i;
  }
  return histogram.size() - 1;
}

}  // namespace hexapod
