#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "hexapod/core/control_core.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

// Stand, then walk (4 cm steps, 1.6 s period), with the measured joints at the standing pose.
bool start_walking(ControlCore& core, JointVector& q) {
  standing_pose(robot(), q);
  return core.command(GaitCommandType::kStand, {}).accepted &&
         core.command(GaitCommandType::kWalk, {0.04, 0.03, 1.6}).accepted;
}

TEST(ControlCore, WalkingOnFlatGroundCyclesAndStaysStable) {
  ControlCore core(robot(), ControllerMode::kLinearSmall, nullptr);
  ASSERT_TRUE(core.command(GaitCommandType::kStand, {}).accepted);
  ASSERT_TRUE(core.command(GaitCommandType::kWalk, {0.04, 0.03, 1.6}).accepted);
  JointVector q{}, goal{};
  standing_pose(robot(), q);
  Stability s;
  std::set<GaitPhase> phases;
  double min_margin = 1.0;
  for (int k = 0; k < 500; ++k) {  // 10 s at 50 Hz; the measured state is the last goal
    core.tick(q, 0.0, 0.0, 0.02, goal, s);
    q = goal;
    phases.insert(s.phase);
    min_margin = std::min(min_margin, s.margin);
    for (std::size_t j = 0; j < kJoints; ++j) {
      ASSERT_GE(goal[j], robot().joint(j).lower);
      ASSERT_LE(goal[j], robot().joint(j).upper);
    }
  }
  EXPECT_EQ(phases, (std::set<GaitPhase>{GaitPhase::kStep2, GaitPhase::kStep3, GaitPhase::kStep4}));
  EXPECT_GT(min_margin, 0.02);  // flat ground: the COG stays well inside every tripod
  EXPECT_GE(core.gait().cycles(), 5u);
  EXPECT_EQ(core.ik_failures(), 0u);
}

TEST(ControlCore, TickDoesNotAllocate) {
  ControlCore core(robot(), ControllerMode::kLinearLarge, nullptr);
  JointVector q{}, goal{};
  ASSERT_TRUE(start_walking(core, q));
  Stability s;
  core.tick(q, 0.1, 0.05, 0.02, goal, s);
  test::alloc_counting(true);
  for (int k = 0; k < 1000; ++k) {
    core.tick(q, 0.1 + 1e-4 * k, 0.05, 0.02, goal, s);
    q = goal;
  }
  test::alloc_counting(false);
  EXPECT_EQ(test::allocations(), 0u);
}

// The fuzzy scheduler behind the core's interface, as the control service wires it.
class Fuzzy final : public GainSchedule {
 public:
  Fuzzy() : s_(FuzzyGainScheduler::from_file(std::string(HEXAPOD_CONFIG_DIR) + "/fuzzy_pd.fll")) {}
  PdGains gains(double e_x, double de_x, double e_y, double de_y) const noexcept override {
    const AxisGains g = s_.evaluate(e_x, de_x, e_y, de_y);
    return {g.x.K_p, g.y.K_p, g.x.K_d, g.y.K_d};
  }

 private:
  FuzzyGainScheduler s_;
};

TEST(ControlCore, FuzzyTickDoesNotAllocateAndCompensates) {
  const Fuzzy fuzzy;
  ControlCore core(robot(), ControllerMode::kFuzzy, &fuzzy);
  JointVector q{}, goal{};
  ASSERT_TRUE(start_walking(core, q));
  Stability s;
  core.tick(q, 0.3, 0.0, 0.02, goal, s);  // pitched 17 deg: the COG lies behind the ideal COG
  test::alloc_counting(true);
  for (int k = 0; k < 200; ++k) core.tick(q, 0.3, 0.0, 0.02, goal, s);
  test::alloc_counting(false);
  EXPECT_EQ(test::allocations(), 0u);
  EXPECT_GT(s.e.y(), 0.0);
  EXPECT_GT(s.theta_c.y(), 0.0);  // the y compensation grew to move the COG forward
}

// Kinematic closed loop (measured joints = last goals, body attitude fixed by the IMU): the body
// shift brings the COG within epsilon of set B's centroid, the guard lets set A lift, and the
// robot keeps walking.
TEST(ControlCore, BodyShiftCentresTheCogOnASlopeSoTheGuardReleases) {
  ASSERT_EQ(robot().compensation.mode, CompensationMode::kBodyShift);
  const Fuzzy fuzzy;
  for (ControllerMode mode : {ControllerMode::kLinearSmall, ControllerMode::kLinearLarge, ControllerMode::kFuzzy}) {
    ControlCore core(robot(), mode, &fuzzy);
    JointVector q{}, goal{};
    ASSERT_TRUE(start_walking(core, q));
    Stability s;
    const double gamma = 22.0 * M_PI / 180.0;
    core.tick(q, gamma, 0.0, 0.02, goal, s);
    const double e0 = s.e.norm();
    bool released = false;
    for (int k = 0; k < 1500 && core.gait().cycles() < 3; ++k) {  // 30 s at 50 Hz
      core.tick(q, gamma, 0.0, 0.02, goal, s);
      q = goal;
      released = released || s.phase == GaitPhase::kStep3;
    }
    EXPECT_GT(e0, 0.02) << to_string(mode);  // 22 deg puts the COG well behind the centroid
    EXPECT_TRUE(released) << to_string(mode);
    EXPECT_GE(core.gait().cycles(), 3u) << to_string(mode);
    EXPECT_EQ(core.gait().fault_reason(), nullptr) << to_string(mode);
    EXPECT_GT(s.theta_c.y(), 0.0) << to_string(mode);  // the body moved uphill over its feet
    EXPECT_EQ(core.ik_failures(), 0u) << to_string(mode);
  }
}

TEST(ControlCore, BodyShiftStopsAtTheWorkspaceWithoutWindUp) {
  ControlCore core(robot(), ControllerMode::kLinearLarge, nullptr);
  JointVector q{}, goal{};
  ASSERT_TRUE(start_walking(core, q));
  Stability s;
  for (int k = 0; k < 1000; ++k) {  // 45 deg: more shift than the legs can give
    core.tick(q, M_PI / 4, 0.0, 0.02, goal, s);
    q = goal;
  }
  EXPECT_GT(core.shift_limited(), 0u);
  EXPECT_EQ(core.ik_failures(), 0u);
  EXPECT_LT(s.theta_c.y(), robot().compensation.max_angle);  // scaled back, not wound up to the bound
  for (std::size_t k = 0; k < kJoints; ++k) {
    EXPECT_GE(goal[k], robot().joint(k).lower);
    EXPECT_LE(goal[k], robot().joint(k).upper);
  }
}

TEST(ControlCore, SensorFaultHoldsUntilANewCommand) {
  ControlCore core(robot(), ControllerMode::kNone, nullptr);
  JointVector q{}, goal{};
  ASSERT_TRUE(start_walking(core, q));
  Stability s;
  for (int k = 0; k < 30; ++k) core.tick(q, 0, 0, 0.02, goal, s);
  core.sensor_fault("joint states missed their deadline");
  core.tick(q, 0, 0, 0.02, goal, s);
  EXPECT_EQ(s.phase, GaitPhase::kHold);
  for (int k = 0; k < 100; ++k) core.tick(q, 0, 0, 0.02, goal, s);
  EXPECT_EQ(s.phase, GaitPhase::kHold);
  ASSERT_TRUE(core.command(GaitCommandType::kWalk, {0.04, 0.03, 1.6}).accepted);
  core.tick(q, 0, 0, 0.02, goal, s);
  EXPECT_EQ(s.phase, GaitPhase::kStep2);
}

}  // namespace
}  // namespace hexapod

namespace hexapod {
namespace {

// Issue: control ticked before its first IMU sample with the attitude taken as level, so on a
// slope the first step 2 released with e far above epsilon. Unknown attitude holds the stance.
TEST(ControlCore, NothingLeavesTheStanceUntilTheAttitudeIsKnown) {
  for (ControllerMode mode : {ControllerMode::kNone, ControllerMode::kLinearSmall}) {
    SCOPED_TRACE(to_string(mode));
    ControlCore core(robot(), mode, nullptr);
    JointVector q{}, goal{}, stand{};
    ASSERT_TRUE(start_walking(core, q));
    stand = q;
    Stability s;
    for (int k = 0; k < 100; ++k) {  // 2 s of joint states without an IMU sample
      core.tick(q, 0.0, 0.0, 0.02, goal, s, false);
      for (std::size_t j = 0; j < kJoints; ++j) ASSERT_NEAR(goal[j], stand[j], 1e-9) << "joint " << j << " tick " << k;
      ASSERT_EQ(s.theta_c.norm(), 0.0);
      ASSERT_NE(s.phase, GaitPhase::kStep3);
    }
    EXPECT_EQ(core.gait().cycles(), 0u);
    for (int k = 0; k < 200; ++k) core.tick(q = goal, 0.0, 0.0, 0.02, goal, s, true);  // attitude known: it walks
    EXPECT_GE(core.gait().cycles(), 1u);
  }
}

}  // namespace
}  // namespace hexapod
