// A scripted open-loop tripod gait, only to check that the simulated robot can walk (the real
// gait with its guard region lives in the control core). Half a cycle: one tripod swings its
// feet forward by step_length on a half-sine of step_height while the other pushes back on
// the ground; then they swap. Feet move along Y0 of the body, so on a slope the robot walks
// along the slope plane. The foot targets go through leg_inverse, as the controller's do.
#pragma once

#include <cmath>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"

namespace hexapod::sim::test {

// Joint goals at time t (s). Returns false if a foot target is unreachable.
inline bool open_loop_tripod(const RobotModel& model, double t, JointVector& q) {
  constexpr double kPi = 3.14159265358979323846;
  const GaitDefaults& g = model.gait;
  const double half = 0.5 * g.period;
  const double phase = std::fmod(t, g.period);
  const bool a_swings = phase < half;
  const double s = (a_swings ? phase : phase - half) / half;  // 0..1 within the half cycle
  for (std::size_t i = 0; i < kLegs; ++i) {
    const bool swing = model.in_set_a(i) == a_swings;
    Vec3 p = neutral_foot(model, i);
    if (swing) {
      p.y() += g.step_length * (s - 0.5);
      p.z() += g.step_height * std::sin(kPi * s);
    } else {
      p.y() += g.step_length * (0.5 - s);
    }
    LegAngles a{};
    if (leg_inverse(model.legs[i], p, a) != IkStatus::kOk) return false;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) q[i * kJointsPerLeg + j] = a[j];
  }
  return true;
}

}  // namespace hexapod::sim::test
