// Last-line safety, applied to every target right before it reaches a backend's write(),
// independent of the controller: non-finite goals are replaced by the last safe goal, goals are
// clamped to the joint limits, and each joint's step is limited to its servo speed times dt.
#pragma once

#include <cstdint>

#include "hexapod/hw/hardware.hpp"
#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"

namespace hexapod::hw {

struct SafetyCounters {
  std::uint64_t non_finite = 0;    // goals that were NaN or infinite
  std::uint64_t clamped = 0;       // goals outside the joint limits
  std::uint64_t rate_limited = 0;  // goals further than max_velocity * dt from the last goal
};

class SafetyFilter {
 public:
  // speed_fraction: the share of each servo's no-load speed a step may use (0, 1].
  SafetyFilter(const RobotModel& model, double speed_fraction = 0.8);

  // Starts from a known pose (the measured one at start-up).
  void reset(const JointVector& q);
  // Makes targets safe in place; dt is the time since the previous call (s). Returns the
  // number of joints it changed.
  int apply(JointTargets& targets, double dt);

  const JointVector& last() const { return last_; }
  const SafetyCounters& counters() const { return counters_; }

 private:
  const RobotModel& model_;
  double speed_fraction_;
  JointVector last_{};
  SafetyCounters counters_;
};

}  // namespace hexapod::hw
