// Summary statistics over seeds: the mean with its 95% confidence interval (Student's t, the
// seeds being independent samples). A difference whose interval contains zero is reported as
// no difference.
#pragma once

#include <cstddef>
#include <vector>

namespace hexapod::experiment {

struct Estimate {
  double mean = 0.0;
  double ci_low = 0.0, ci_high = 0.0;  // 95%; equal to the mean for n = 1
  std::size_t n = 0;                   // finite samples used
};

// Two-sided 95% quantile of Student's t with df degrees of freedom (df >= 1).
double t_quantile_95(std::size_t df);
// NaN samples are left out; n = 0 gives NaN everywhere.
Estimate estimate(const std::vector<double>& samples);

}  // namespace hexapod::experiment
