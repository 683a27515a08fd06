// Holds that end: every hold with torque on escalates, past hold_limit, to the planned sit
// (GatewayCore over the fault-injecting double): the feet stay where they are, the body goes down
// at sit_speed with the COG's projection inside the support polygon, then torque goes off, and
// only a commanded RELAX ends it.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "gateway_core_fixture.hpp"
#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/stability.hpp"

namespace hexapod::supervisor {
namespace {

constexpr double kLimit = 1.0;  // s, hold_limit of these tests (the robot description's is 10 s)

GatewayPolicy bounded(bool follow_gait, bool hold_at_start = false, double safe_timeout = 0.5) {
  GatewayPolicy p;
  p.period = T;
  p.safe_timeout = safe_timeout;
  p.hold_at_start = hold_at_start;
  p.follow_gait = follow_gait;
  p.hold_limit = kLimit;
  return p;
}

// S_m of the COG (body frame level: the loopback IMU reports no tilt) over all six feet.
double margin_of(const JointVector& q) {
  RobotFrames f;
  robot_forward(model(), q, f);
  const Vec3 cog = robot_cog(model(), f, Mat3::Identity());
  std::array<Vec2, kLegs> feet{};
  for (std::size_t i = 0; i < kLegs; ++i) feet[i] = f.legs[i].foot().head<2>();
  SupportPolygon poly;
  support_polygon(feet, {true, true, true, true, true, true}, poly);
  return stability_margin(poly, cog.head<2>());
}

class PlannedSitTest : public GatewayCoreTest {
 protected:
  explicit PlannedSitTest(GatewayPolicy p = bounded(true)) : GatewayCoreTest(p) {}
  // Stands the robot up on commands of the standing pose (and a standing gait when followed).
  void stand_up() {
    if (policy_.follow_gait) core().gait(true);
    const JointVector stand = core().stand();
    run(150, &stand);  // 3 s: from the loopback's start pose, rate-limited
    ASSERT_LT(max_diff(state_.position, stand), 1e-9);
    ASSERT_EQ(core().reason(), HoldReason::kNone);
  }
  // Runs the hold `cause` sets up until the sit is done; checks the bound, the motion and the end.
  void expect_sit(HoldReason cause, const std::function<void()>& hold, const JointVector* goal) {
    hold();
    run(1, goal);
    if (core().held_since() < 0.0) run(1, goal);  // a fault latches after the cycle's read
    // The hold itself, torque on, up to the bound (its reason may change on the way: HOLD, SAFE).
    ASSERT_GE(core().held_since(), 0.0) << to_string(core().reason());
    const double held_from = core().held_since();
    while (!core().sitting()) {
      ASSERT_LT(t_ - held_from, kLimit + 3 * T) << "no sit past the hold limit";
      ASSERT_NE(core().reason(), HoldReason::kNone);
      ASSERT_TRUE(fake_.writes.back().torque_enable);
      run(1, goal);
    }
    EXPECT_GE(t_ - held_from, kLimit) << "sat down before the hold limit";
    const std::size_t first = fake_.writes.size();  // writes[first - 1]: the sit's first
    ASSERT_TRUE(core().sitting()) << to_string(core().reason());
    EXPECT_EQ(core().sit_cause(), cause);
    EXPECT_EQ(core().reason(), HoldReason::kPlannedSit);
    GatewayHealth h = gateway_health(core(), "", HwResult::kOk, false, "", "");
    EXPECT_EQ(h.level, hw::DiagLevel::kError);
    EXPECT_EQ(h.fault, GatewayFault::kPlannedSit);
    EXPECT_NE(h.message.find(to_string(cause)), std::string::npos) << h.message;
    const JointVector before = fake_.writes[first - 2].position;
    for (int k = 0; k < 500 && !core().seated(); ++k) run(1, goal);  // up to 10 s
    ASSERT_TRUE(core().seated());
    const std::size_t seated_at = fake_.writes.size();
    // Feet fixed in x, y; the chest lowered at most sit_speed per cycle; the COG inside throughout.
    std::array<Vec3, kLegs> feet0{};
    for (std::size_t i = 0; i < kLegs; ++i) feet0[i] = foot_position(model().legs[i], leg_angles(before, i));
    double prev_dz = 0.0, min_margin = margin_of(before);
    for (std::size_t w = first - 1; w < seated_at; ++w) {
      const JointVector& q = fake_.writes[w].position;
      ASSERT_TRUE(fake_.writes[w].torque_enable) << "write " << w;
      double dz = 0.0;
      for (std::size_t i = 0; i < kLegs; ++i) {
        const Vec3 p = foot_position(model().legs[i], leg_angles(q, i));
        EXPECT_LT((p - feet0[i]).head<2>().norm(), 1e-6) << "leg " << i << " write " << w;
        dz += (p.z() - feet0[i].z()) / kLegs;
      }
      EXPECT_LE(dz - prev_dz, policy_.sit_speed * T + 1e-9) << "write " << w;
      EXPECT_GE(dz, prev_dz - 1e-9) << "write " << w;
      prev_dz = dz;
      min_margin = std::min(min_margin, margin_of(q));
    }
    EXPECT_GT(min_margin, 0.0);
    const double height = -foot_position(model().legs[0], leg_angles(fake_.writes[seated_at - 1].position, 0)).z();
    EXPECT_NEAR(height, policy_.sit_height, 2e-3);
    // Down: torque off, and it stays so whatever is commanded, until a RELAX.
    run(50, goal);
    for (std::size_t w = seated_at; w < fake_.writes.size(); ++w) EXPECT_FALSE(fake_.writes[w].torque_enable) << w;
    EXPECT_TRUE(core().sitting());
  }
};

TEST_F(PlannedSitTest, ASecondWriterHoldEndsInASitThenARelaxEndsIt) {
  stand_up();
  const JointVector stand = core().stand();
  expect_sit(HoldReason::kSecondWriter, [&] { core().second_writer(true); }, &stand);
  core().second_writer(false);  // the cause is gone: still down, torque off, until RELAX
  run(10, &stand);
  EXPECT_TRUE(core().sitting());
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  core().gait(true);  // a standing gait is not an acknowledgement
  run(10, &stand);
  EXPECT_TRUE(core().sitting());
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  core().gait(false, false, /*relax_commanded=*/true);  // the operator's RELAX
  auto c = run(1, &stand);
  EXPECT_TRUE(c.sit_changed);
  EXPECT_FALSE(core().sitting());
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  EXPECT_EQ(core().reason(), HoldReason::kGaitRelaxed);
  core().gait(true);  // STAND: follows it again, rate-limited from where it sat
  run(200, &stand);
  EXPECT_LT(max_diff(state_.position, stand), 1e-9);
  EXPECT_FALSE(core().sitting());
}

TEST_F(PlannedSitTest, AHardwareFaultHoldEndsInASit) {
  stand_up();
  const JointVector stand = core().stand();
  expect_sit(HoldReason::kHardwareFault, [&] { fake_.fail_read(fake_.reads(), 100000, HwResult::kFault); }, &stand);
}

TEST_F(PlannedSitTest, AGoalWriteThatKeepsFailingEndsInASit) {
  stand_up();
  const JointVector stand = core().stand();
  // Writes fail from the next one on; the sit's own writes fail too, so nothing moves on the
  // servos: the sit still runs its course and ends with torque off requested.
  fake_.fail_write(fake_.writes.size(), 100000, HwResult::kTimeout);
  run(2, &stand);  // the failed write latches the fault; the next cycle holds on it
  ASSERT_EQ(core().reason(), HoldReason::kWriteFailed);
  const double held_from = core().held_since();
  while (!core().sitting() && t_ - held_from < kLimit + 0.5) run(1, &stand);
  EXPECT_TRUE(core().sitting());
  EXPECT_EQ(core().sit_cause(), HoldReason::kWriteFailed);
  EXPECT_GE(t_ - held_from, kLimit);
}

TEST_F(PlannedSitTest, ARestartedControlThatNeverStandsEndsInASit) {
  stand_up();
  const JointVector stand = core().stand();
  expect_sit(HoldReason::kNewControl, [&] { core().gait(false, /*new_writer=*/true); }, &stand);
}

class SilentCommands : public PlannedSitTest {
 protected:
  SilentCommands() : PlannedSitTest(bounded(false, true, 0.3)) {}
};

// No commands: HOLD, then SAFE at the standing pose after 0.3 s; that is a hold too.
TEST_F(SilentCommands, TheSafeStateIsBoundedToo) {
  stand_up();
  expect_sit(HoldReason::kSafeState, [&] { run(20); }, nullptr);
}

class TorqueOnAtStart : public PlannedSitTest {
 protected:
  TorqueOnAtStart() : PlannedSitTest(bounded(false, true)) {}
};

TEST_F(TorqueOnAtStart, WaitingWithTorqueOnIsAHoldWithABound) {
  stand_up();  // then a restart of the gateway as the robot stands: no command yet
  core_.reset();
  fake_.writes.clear();
  expect_sit(HoldReason::kNoCommandYet, [&] { core(); }, nullptr);
}

TEST_F(PlannedSitTest, AHoldThatEndsInTimeIsNoSit) {
  stand_up();
  const JointVector stand = core().stand();
  core().second_writer(true);
  run(static_cast<int>((kLimit - 0.2) / T), &stand);
  core().second_writer(false);
  run(5, &stand);
  core().second_writer(true);  // a new hold: its own bound, from now
  run(static_cast<int>((kLimit - 0.2) / T), &stand);
  EXPECT_FALSE(core().sitting());
  EXPECT_EQ(core().reason(), HoldReason::kSecondWriter);
}

}  // namespace
}  // namespace hexapod::supervisor
