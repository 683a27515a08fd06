#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hexapod/core/gait.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

const GaitParams kWalk{0.04, 0.03, 1.6};

TEST(Gait, CommandsFollowTheStateMachine) {
  Gait g(robot());
  EXPECT_EQ(g.phase(), GaitPhase::kRelaxed);
  const CommandResult relaxed = g.command(GaitCommandType::kWalk, kWalk, false);
  EXPECT_FALSE(relaxed.accepted);
  EXPECT_NE(std::string(relaxed.why()).find("stand first"), std::string::npos);
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, kWalk, false).accepted);
  EXPECT_EQ(g.phase(), GaitPhase::kStep2);
  EXPECT_FALSE(g.command(GaitCommandType::kStand, {}, false).accepted);  // stop first
}

TEST(Gait, WalkingRepeatsSteps234WithTheDocumentedDurations) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  g.command(GaitCommandType::kWalk, kWalk, false);
  FootTargets feet;
  std::vector<GaitPhase> seen;
  std::vector<double> entered;
  const double dt = 0.001;
  for (int k = 0; k < 5000; ++k) {  // 5 s = 3.125 cycles
    g.update(dt, 0.0, feet);
    if (seen.empty() || seen.back() != g.phase()) {
      seen.push_back(g.phase());
      entered.push_back(k * dt);
    }
  }
  ASSERT_GE(seen.size(), 9u);
  for (std::size_t i = 0; i + 1 < seen.size(); ++i) {
    const GaitPhase next = seen[i] == GaitPhase::kStep2 ? GaitPhase::kStep3
                         : seen[i] == GaitPhase::kStep3 ? GaitPhase::kStep4 : GaitPhase::kStep2;
    EXPECT_EQ(seen[i + 1], next) << i;
  }
  EXPECT_NEAR(entered[1] - entered[0], 0.25 * 1.6 - dt, 2 * dt);  // step 2 (first one from t=0)
  EXPECT_NEAR(entered[2] - entered[1], 0.5 * 1.6, 2 * dt);         // step 3
  EXPECT_NEAR(entered[3] - entered[2], 0.25 * 1.6, 2 * dt);        // step 4
  EXPECT_EQ(g.cycles(), 3u);
}

TEST(Gait, SwingAndSupportSetsPerStep) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  g.command(GaitCommandType::kWalk, kWalk, false);
  FootTargets feet;
  const double h = robot().gait.stance_height;
  auto check = [&](GaitPhase phase, bool a_lifted, bool b_lifted) {
    for (int k = 0; k < 10000 && g.phase() != phase; ++k) g.update(0.001, 0.0, feet);
    for (int k = 0; k < 150; ++k) g.update(0.001, 0.0, feet);  // into the middle of the step
    ASSERT_EQ(g.phase(), phase);
    for (std::size_t i = 0; i < kLegs; ++i) {
      const bool lifted = robot().in_set_a(i) ? a_lifted : b_lifted;
      if (lifted) EXPECT_GT(feet[i].z(), -h + 0.01) << robot().legs[i].name;
      else EXPECT_NEAR(feet[i].z(), -h, 1e-12) << robot().legs[i].name;
      EXPECT_EQ(g.supporting_legs()[i], !lifted) << robot().legs[i].name;
    }
  };
  check(GaitPhase::kStep3, false, true);
  EXPECT_FALSE(g.controller_active());
  check(GaitPhase::kStep4, true, false);
  EXPECT_TRUE(g.controller_active());
  check(GaitPhase::kStep2, true, false);
  EXPECT_TRUE(g.controller_active());
}

TEST(Gait, StanceFeetMoveBackwardsSoTheBodyMovesForward) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  g.command(GaitCommandType::kWalk, kWalk, false);
  FootTargets feet;
  for (int k = 0; k < 10000 && g.phase() != GaitPhase::kStep3; ++k) g.update(0.001, 0.0, feet);
  const std::size_t a = robot().set_a[0];
  const double y0 = feet[a].y();
  for (int k = 0; k < 700; ++k) g.update(0.001, 0.0, feet);
  EXPECT_LT(feet[a].y(), y0 - 0.025);  // set A thrusts back during step 3
}

TEST(Gait, StopReturnsToStandFromStep2) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  g.command(GaitCommandType::kWalk, kWalk, false);
  FootTargets feet;
  for (int k = 0; k < 700; ++k) g.update(0.001, 0.0, feet);
  ASSERT_EQ(g.phase(), GaitPhase::kStep3);
  ASSERT_TRUE(g.command(GaitCommandType::kStop, {}, false).accepted);
  for (int k = 0; k < 3000; ++k) g.update(0.001, 0.0, feet);
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
  for (std::size_t i = 0; i < kLegs; ++i) EXPECT_NEAR((feet[i] - neutral_foot(robot(), i)).norm(), 0.0, 1e-12);
}

TEST(Gait, BadWalkParametersAreRejectedWithAReason) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  struct Case { GaitParams p; const char* expect; Refusal kind; };
  const Case cases[] = {
      {{NAN, 0.03, 1.6}, "finite", Refusal::kNotFinite},
      {{0.04, INFINITY, 1.6}, "finite", Refusal::kNotFinite},
      {{0.04, 0.03, -1.0}, "period", Refusal::kPeriod},
      {{0.04, 0.03, 0.0}, "period", Refusal::kPeriod},
      {{-0.01, 0.03, 1.6}, "negative", Refusal::kStepLength},
      {{0.04, 0.5, 1.6}, "step_height", Refusal::kStepHeight},
      {{0.60, 0.03, 1.6}, "workspace of leg", Refusal::kWorkspace},
  };
  for (const Case& c : cases) {
    const CommandResult r = g.command(GaitCommandType::kWalk, c.p, false);
    EXPECT_FALSE(r.accepted) << c.expect;
    EXPECT_NE(std::string(r.why()).find(c.expect), std::string::npos) << r.why();
    EXPECT_EQ(r.refusal, c.kind) << r.why();
    EXPECT_EQ(g.phase(), GaitPhase::kStand);
  }
}

TEST(Gait, Step2GuardWaitsForTheCogThenTimesOut) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  g.command(GaitCommandType::kWalk, kWalk, true);
  FootTargets feet;
  const double eps = robot().gait.epsilon;
  for (int k = 0; k < 500; ++k) g.update(0.001, 2 * eps, feet);
  EXPECT_TRUE(g.waiting_for_cog());
  for (std::size_t i = 0; i < kLegs; ++i) EXPECT_TRUE(g.supporting_legs()[i]);  // A has not lifted
  g.update(0.001, 0.5 * eps, feet);
  EXPECT_FALSE(g.waiting_for_cog());
  for (int k = 0; k < 10000 && g.phase() != GaitPhase::kStep2; ++k) g.update(0.001, 0.0, feet);
  for (int k = 0; k < 10000 && g.phase() == GaitPhase::kStep2; ++k) g.update(0.001, 0.0, feet);
  for (int k = 0; k < 10000 && g.phase() != GaitPhase::kStep2; ++k) g.update(0.001, 0.0, feet);
  // A COG that never arrives: the gait holds with the reason after guard_timeout.
  const int ticks = static_cast<int>(robot().gait.guard_timeout / 0.001) + 10;
  for (int k = 0; k < ticks; ++k) g.update(0.001, 2 * eps, feet);
  EXPECT_EQ(g.phase(), GaitPhase::kHold);
  ASSERT_NE(g.fault_reason(), nullptr);
  EXPECT_NE(std::string(g.fault_reason()).find("guard"), std::string::npos);
  EXPECT_TRUE(g.command(GaitCommandType::kWalk, kWalk, true).accepted);  // a new command resumes
  EXPECT_EQ(g.fault_reason(), nullptr);
}

// The walking phases by name, for the wire's numbers too (GaitState.phase).
TEST(GaitPhases, WalkingIsTheTripodsStepsAndTheWaveGaitsPhases) {
  for (GaitPhase p : {GaitPhase::kStep2, GaitPhase::kStep3, GaitPhase::kStep4, GaitPhase::kStepIn, GaitPhase::kWalk,
                      GaitPhase::kStepOut})
    EXPECT_TRUE(is_walking(p)) << to_string(p);
  for (GaitPhase p : {GaitPhase::kRelaxed, GaitPhase::kStand, GaitPhase::kHold}) EXPECT_FALSE(is_walking(p)) << to_string(p);
  EXPECT_TRUE(is_walking(std::uint8_t{3}));
  EXPECT_FALSE(is_walking(std::uint8_t{5}));
  EXPECT_FALSE(is_walking(std::uint8_t{200}));
}

}  // namespace
}  // namespace hexapod
