#include "hexapod/experiment/stats.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace hexapod::experiment {

double t_quantile_95(std::size_t df) {
  // t_{0.975, df}, df = 1..30 (any statistics table); beyond 30 the normal's 1.96 is within 2%.
  static constexpr std::array<double, 30> kT = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                                2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                                2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (df == 0) return std::numeric_limits<double>::quiet_NaN();
  return df <= kT.size() ? kT[df - 1] : 1.96;
}

Estimate estimate(const std::vector<double>& samples) {
  Estimate e;
  double sum = 0.0;
  for (double x : samples)
    if (std::isfinite(x)) {
      sum += x;
      ++e.n;
    }
  if (e.n == 0) {
    e.mean = e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  e.mean = sum / static_cast<double>(e.n);
  if (e.n == 1) {
    e.ci_low = e.ci_high = e.mean;
    return e;
  }
  double ss = 0.0;
  for (double x : samples)
    if (std::isfinite(x)) ss += (x - e.mean) * (x - e.mean);
  const double half = t_quantile_95(e.n - 1) * std::sqrt(ss / static_cast<double>(e.n - 1) / static_cast<double>(e.n));
  e.ci_low = e.mean - half;
  e.ci_high = e.mean + half;
  return e;
}

}  // namespace hexapod::experiment
