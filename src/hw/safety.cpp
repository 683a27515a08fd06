#include "hexapod/hw/safety.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::hw {

SafetyFilter::SafetyFilter(const RobotModel& model, double speed_fraction)
    : model_(model), speed_fraction_(std::clamp(speed_fraction, 1e-3, 1.0)) {
  standing_pose(model, last_);
}

void SafetyFilter::reset(const JointVector& q) {
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& js = model_.joint(k);
    last_[k] = std::isfinite(q[k]) ? std::clamp(q[k], js.lower, js.upper) : 0.5 * (js.lower + js.upper);
  }
}

int SafetyFilter::apply(JointTargets& t, double dt) {
  int changed = 0;
  const double step_dt = std::isfinite(dt) && dt > 0.0 ? dt : 0.0;
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& js = model_.joint(k);
    double q = t.position[k];
    bool touched = false;
    if (!std::isfinite(q)) {
      q = last_[k];
      ++counters_.non_finite;
      touched = true;
    }
    if (q < js.lower || q > js.upper) {
      q = std::clamp(q, js.lower, js.upper);
      ++counters_.clamped;
      touched = true;
    }
    const double max_step = speed_fraction_ * js.max_velocity * step_dt;
    if (std::abs(q - last_[k]) > max_step) {
      q = last_[k] + std::copysign(max_step, q - last_[k]);
      ++counters_.rate_limited;
      touched = true;
    }
    t.position[k] = q;
    last_[k] = q;
    changed += touched ? 1 : 0;
  }
  return changed;
}

}  // namespace hexapod::hw
