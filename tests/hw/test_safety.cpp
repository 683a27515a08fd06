#include <cmath>

#include <gtest/gtest.h>

#include "hexapod/hw/safety.hpp"
#include "robot.hpp"

namespace hexapod::hw {
namespace {

using hexapod::test::robot;

TEST(Safety, NonFiniteGoalsNeverPass) {
  SafetyFilter f(robot());
  JointVector q{};
  standing_pose(robot(), q);
  f.reset(q);
  JointTargets t;
  t.position = q;
  t.position[3] = NAN;
  t.position[7] = INFINITY;
  t.position[8] = -INFINITY;
  EXPECT_EQ(f.apply(t, 0.02), 3);
  for (std::size_t k = 0; k < kJoints; ++k) EXPECT_EQ(t.position[k], q[k]) << k;
  EXPECT_EQ(f.counters().non_finite, 3u);
}

TEST(Safety, ClampsToLimitsAndLimitsTheRate) {
  SafetyFilter f(robot(), 1.0);
  JointVector q{};
  standing_pose(robot(), q);
  f.reset(q);
  const JointSpec& coxa = robot().joint(0);
  JointTargets t;
  t.position = q;
  t.position[0] = coxa.upper + 1.0;  // far outside and far away
  f.apply(t, 0.02);
  EXPECT_NEAR(t.position[0], q[0] + coxa.max_velocity * 0.02, 1e-12);
  EXPECT_EQ(f.counters().clamped, 1u);
  EXPECT_EQ(f.counters().rate_limited, 1u);
  for (int k = 0; k < 1000; ++k) {
    t.position[0] = coxa.upper + 1.0;
    f.apply(t, 0.02);
    ASSERT_LE(t.position[0], coxa.upper);
  }
  EXPECT_NEAR(t.position[0], coxa.upper, 1e-12);
  t.position[0] = coxa.upper;
  EXPECT_EQ(f.apply(t, NAN), 0);  // an invalid dt allows no motion; the same goal is fine
}

}  // namespace
}  // namespace hexapod::hw
