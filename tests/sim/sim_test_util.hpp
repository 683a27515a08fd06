// Shared helpers of the simulator tests: the project's robot description and a standing run.
#pragma once

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/sim/sim_backend.hpp"
#include "robot.hpp"

namespace hexapod::sim::test {

using hexapod::test::robot;

inline JointVector stand() {
  JointVector q{};
  EXPECT_EQ(standing_pose(robot(), q), IkStatus::kOk);
  return q;
}

inline hw::JointTargets targets(const JointVector& q) {
  hw::JointTargets t;
  t.position = q;
  return t;
}

inline SimOptions lockstep(double slope_deg, std::uint64_t seed = 7) {
  SimOptions o;
  o.mode = StepMode::kLockstep;
  o.slope_deg = slope_deg;
  o.seed = seed;
  return o;
}

inline double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace hexapod::sim::test
