// The gateway's policy in-process (GatewayCore) over a fault-injecting double around the loopback
// backend: what reaches the servos in each mode, and how faults latch and clear.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "gateway_core_fixture.hpp"
#include "hexapod/core/kinematics.hpp"

namespace hexapod::supervisor {
namespace {

TEST_F(GatewayCoreTest, BeforeTheFirstCommandNothingMovesAndTorqueStaysOff) {
  core();
  run(100);  // 2 s
  ASSERT_EQ(fake_.writes.size(), 100u);
  for (const auto& w : fake_.writes) {
    EXPECT_FALSE(w.torque_enable);
    EXPECT_EQ(max_diff(w.position, start_), 0.0);
  }
  EXPECT_EQ(core().mode(), CommandMode::kWaiting);
  EXPECT_EQ(core().reason(), HoldReason::kNoCommandYet);
  EXPECT_TRUE(core().relaxed());
}

class RelaxAtStartWithoutGait : public GatewayCoreTest {  // at_start relax, not following a gait
 protected:
  RelaxAtStartWithoutGait() : GatewayCoreTest(GatewayPolicy{T, 1.0, false, false, false, 0.8}) {}
};

TEST_F(RelaxAtStartWithoutGait, WaitingAloneKeepsTorqueOff) {
  core();
  run(20);
  for (const auto& w : fake_.writes) EXPECT_FALSE(w.torque_enable);
  EXPECT_EQ(core().reason(), HoldReason::kNoCommandYet);
}

class HoldAtStart : public GatewayCoreTest {
 protected:
  HoldAtStart() : GatewayCoreTest(GatewayPolicy{T, 1.0, false, true, false, 0.8}) {}
};

TEST_F(HoldAtStart, TorqueOnWhereTheJointsAreAndNoGoalElsewhere) {
  core();
  run(50);
  for (const auto& w : fake_.writes) {
    EXPECT_TRUE(w.torque_enable);
    EXPECT_EQ(max_diff(w.position, start_), 0.0);
  }
}

class NoGait : public GatewayCoreTest {  // a joint-command client without a GaitState (at_start hold)
 protected:
  NoGait() : GatewayCoreTest(GatewayPolicy{T, 0.5, false, true, false, 0.8}) {}
};

TEST_F(NoGait, CommandsAreFollowedThenHeldWhenSilentThenTheSafeStandingPose) {
  const JointVector goal = moved_goal();
  run(50, &goal);  // 1 s of commands: reached, rate-limited
  EXPECT_EQ(core().mode(), CommandMode::kActive);
  EXPECT_LT(max_diff(state_.position, goal), 1e-9);
  // Silent: HOLD after 3.5 periods, where the joints are.
  const auto c = run(5);
  EXPECT_EQ(core().mode(), CommandMode::kHold);
  EXPECT_EQ(core().reason(), HoldReason::kCommandsSilent);
  EXPECT_LT(max_diff(fake_.writes.back().position, goal), 1e-9);
  (void)c;
  // Past the safe timeout (0.5 s): SAFE, back to the standing pose, torque still on.
  run(50);
  EXPECT_EQ(core().mode(), CommandMode::kSafe);
  EXPECT_LT(max_diff(state_.position, core().stand()), 1e-9);
  EXPECT_TRUE(fake_.writes.back().torque_enable);
  // A command again: ACTIVE.
  run(1, &goal);
  EXPECT_EQ(core().mode(), CommandMode::kActive);
}

TEST_F(NoGait, ANonFiniteGoalNeverReachesTheServos) {
  JointVector goal = moved_goal();
  goal[4] = NAN;
  run(20, &goal);
  for (const auto& w : fake_.writes)
    for (double q : w.position) EXPECT_TRUE(std::isfinite(q));
  EXPECT_GT(core().safety().counters().non_finite, 0u);
}

TEST_F(NoGait, AHardwareFaultForKCyclesHoldsTheLastSafeGoalThenFollowsAgain) {
  core();
  fake_.fail_read(11, 5, HwResult::kFault);  // reads 11..15 (read 0 is start's)
  const JointVector stay = start_;
  run(10, &stay);
  const JointVector goal = moved_goal();
  auto c = run(1, &goal);  // read 11: kFault
  EXPECT_TRUE(c.fault_changed);
  EXPECT_TRUE(core().faulted());
  EXPECT_EQ(core().fault(), HoldReason::kHardwareFault);
  const std::size_t at_fault = fake_.writes.size();
  c = run(4, &goal);  // still faulted: the goal is not followed
  for (std::size_t k = at_fault; k < fake_.writes.size(); ++k)
    EXPECT_EQ(max_diff(fake_.writes[k].position, fake_.writes[at_fault - 1].position), 0.0) << "write " << k;
  EXPECT_EQ(core().reason(), HoldReason::kHardwareFault);
  c = run(1, &goal);  // read 16: ok, the latch clears
  EXPECT_TRUE(c.fault_changed);
  EXPECT_FALSE(core().faulted());
  run(30, &goal);
  EXPECT_LT(max_diff(state_.position, goal), 1e-9);
}

TEST_F(NoGait, AWriteThatDidNotGoOutIsAFaultButATimedOutReadIsNot) {
  core();
  fake_.fail_read(3, 2, HwResult::kTimeout);
  const JointVector stay = start_;
  auto c = run(5, &stay);
  EXPECT_FALSE(core().faulted());  // a timeout or a corrupt reply: counted by the shell, not a stop
  fake_.fail_write(6, 1, HwResult::kTimeout);
  run(1, &stay);
  c = run(1, &stay);  // write 6
  EXPECT_EQ(c.write, HwResult::kTimeout);
  EXPECT_TRUE(core().faulted());
  EXPECT_EQ(core().fault(), HoldReason::kWriteFailed);
  c = run(1, &stay);
  EXPECT_FALSE(core().faulted());
}

TEST_F(NoGait, ASecondWriterHoldsAndFollowsNeither) {
  const JointVector goal = moved_goal();
  core();
  core().second_writer(true);
  run(20, &goal);
  EXPECT_EQ(core().reason(), HoldReason::kSecondWriter);
  EXPECT_EQ(max_diff(state_.position, start_), 0.0);
  core().second_writer(false);
  run(30, &goal);
  EXPECT_LT(max_diff(state_.position, goal), 1e-9);
}

TEST_F(GatewayCoreTest, TorqueFollowsTheGaitAndRelaxTurnsItOff) {
  const JointVector goal = moved_goal();
  core();
  run(5, &goal);  // commands but the gait is relaxed (no GaitState yet): torque off
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  core().gait(true);
  run(30, &goal);
  EXPECT_TRUE(fake_.writes.back().torque_enable);
  EXPECT_LT(max_diff(state_.position, goal), 1e-9);
  core().gait(false);  // RELAX
  run(1, &goal);
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  EXPECT_EQ(core().reason(), HoldReason::kGaitRelaxed);
  EXPECT_TRUE(core().relaxed());
}

// A control service restarted under a standing robot starts relaxed: that is not a request to
// drop it. The gateway holds the last goal with torque on whatever the new control commands, until
// it stands; a RELAX (or STOP) it accepts ends the hold with torque off.
TEST_F(GatewayCoreTest, ARestartedControlStartingRelaxedDoesNotDropAStandingRobot) {
  const JointVector goal = moved_goal();
  core().gait(true);
  run(30, &goal);  // standing where the first control put it
  ASSERT_TRUE(fake_.writes.back().torque_enable);
  const JointVector held = fake_.writes.back().position;
  core().gait(false, /*new_writer=*/true);  // the new control's first GaitState: RELAXED
  const JointVector stand = core().stand();
  run(20, &stand);  // its commands (the standing pose) are not followed
  EXPECT_TRUE(core().new_control_hold());
  EXPECT_EQ(core().reason(), HoldReason::kNewControl);
  for (std::size_t k = fake_.writes.size() - 20; k < fake_.writes.size(); ++k) {
    EXPECT_TRUE(fake_.writes[k].torque_enable) << k;
    EXPECT_EQ(max_diff(fake_.writes[k].position, held), 0.0) << k;
  }
  core().gait(false);  // its GaitState again, still relaxed, no command: the hold stays
  run(1, &stand);
  EXPECT_TRUE(fake_.writes.back().torque_enable);
  core().gait(true);  // STAND accepted: follows it again
  run(30, &stand);
  EXPECT_FALSE(core().new_control_hold());
  EXPECT_LT(max_diff(state_.position, stand), 1e-9);
}

TEST_F(GatewayCoreTest, ARelaxTheNewControlAcceptsEndsTheHoldWithTorqueOff) {
  const JointVector goal = moved_goal();
  core().gait(true);
  run(30, &goal);
  core().gait(false, true);
  run(5, &goal);
  EXPECT_TRUE(fake_.writes.back().torque_enable);
  core().gait(false, false, /*relax_commanded=*/true);
  run(1, &goal);
  EXPECT_FALSE(core().new_control_hold());
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  EXPECT_EQ(core().reason(), HoldReason::kGaitRelaxed);
}

TEST_F(GatewayCoreTest, TheSameControlsRelaxStillTurnsTorqueOff) {
  const JointVector goal = moved_goal();
  core().gait(true);
  run(10, &goal);
  core().gait(false);  // no new writer: its own RELAX
  run(1, &goal);
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  EXPECT_FALSE(core().new_control_hold());
}

// Issue 26 item 2: a gateway restarted under a standing robot (the servos kept torque through a
// kill -9) holds where the joints are, torque on, whatever the new control commands, until it
// stands; a RELAX it accepts then turns torque off explicitly.
TEST_F(GatewayCoreTest, TorqueFoundOnAtStartIsHeldWhereTheJointsAreUntilARelaxIsCommanded) {
  fake_.torque_found = true;
  core();
  EXPECT_TRUE(core().torque_adopted());
  EXPECT_TRUE(core().new_control_hold());
  const JointVector stand = core().stand();
  run(10);  // no control yet
  core().gait(false);  // the new control's first GaitState: RELAXED, no command
  run(20, &stand);     // its commands (the standing pose) are not followed
  ASSERT_EQ(fake_.writes.size(), 30u);
  for (const auto& w : fake_.writes) {
    EXPECT_TRUE(w.torque_enable);
    EXPECT_EQ(max_diff(w.position, start_), 0.0) << "a goal away from where the joints were";
  }
  EXPECT_FALSE(core().relaxed());
  core().gait(false, false, /*relax_commanded=*/true);  // hexapod_cmd relax
  run(1, &stand);
  EXPECT_FALSE(fake_.writes.back().torque_enable);
  EXPECT_FALSE(core().new_control_hold());
  EXPECT_FALSE(core().torque_adopted());
  EXPECT_TRUE(core().relaxed());
}

TEST_F(GatewayCoreTest, TorqueFoundOnAndAStandingGaitFollowsItsCommands) {
  fake_.torque_found = true;
  const JointVector goal = moved_goal();
  core().gait(true);  // a control that was standing all along
  run(30, &goal);
  EXPECT_FALSE(core().new_control_hold());
  EXPECT_TRUE(fake_.writes.back().torque_enable);
  EXPECT_LT(max_diff(state_.position, goal), 1e-9);
}

TEST_F(RelaxAtStartWithoutGait, TorqueFoundOnHoldsWhereTheJointsAreBeforeTheFirstCommand) {
  fake_.torque_found = true;
  core();
  run(10);
  for (const auto& w : fake_.writes) {
    EXPECT_TRUE(w.torque_enable);
    EXPECT_EQ(max_diff(w.position, start_), 0.0);
  }
}

TEST_F(NoGait, AClosedBackendIsReportedForTheShellToStop) {
  core();
  fake_.fail_read(2, 100, HwResult::kClosed);
  const JointVector stay = start_;
  run(1, &stay);
  EXPECT_EQ(run(1, &stay).read, HwResult::kClosed);
  EXPECT_FALSE(core().faulted());  // not a hold: the shell's safe stop and exit
}

TEST_F(NoGait, ShutdownStepsToTheStandingPoseRateLimited) {
  const JointVector goal = moved_goal();
  run(50, &goal);
  int steps = 0;
  while (!core().step_to_stand(t_, state_) && steps < 200) ++steps;
  EXPECT_GE(steps, 2);  // rate-limited: 0.3 rad is not one period's step
  EXPECT_LT(steps, 200);
  EXPECT_LT(max_diff(state_.position, core().stand()), 1e-3 + 1e-9);
}

}  // namespace
}  // namespace hexapod::supervisor

namespace hexapod::supervisor {
namespace {

// The gateway's status is the control service's fault contract: ERROR carries its fault kind
// (GatewayStatus.fault), and nothing below ERROR carries one.
TEST_F(NoGait, TheGatewaysStatusNamesItsFaultKindOnlyAtError) {
  core();
  const JointVector stay = start_;
  run(10, &stay);
  GatewayHealth h = gateway_health(core(), "", HwResult::kOk, false, "", "");
  EXPECT_EQ(h.level, hw::DiagLevel::kOk);
  EXPECT_EQ(h.fault, GatewayFault::kNone);
  h = gateway_health(core(), "", HwResult::kTimeout, false, "", "");  // counted, not a reason to stop
  EXPECT_EQ(h.level, hw::DiagLevel::kWarn);
  EXPECT_EQ(h.fault, GatewayFault::kNone);
  h = gateway_health(core(), "", HwResult::kClosed, false, "", "");
  EXPECT_EQ(h.level, hw::DiagLevel::kError);
  EXPECT_EQ(h.fault, GatewayFault::kBackendClosed);
  h = gateway_health(core(), "", HwResult::kOk, true, "2 joint-command writers: a, b", "");
  EXPECT_EQ(h.level, hw::DiagLevel::kError);
  EXPECT_EQ(h.fault, GatewayFault::kSecondWriter);
  EXPECT_NE(h.message.find("2 joint-command writers: a, b"), std::string::npos) << h.message;
  fake_.fail_read(fake_.reads(), 1, HwResult::kFault);
  run(1, &stay);
  ASSERT_TRUE(core().faulted());
  h = gateway_health(core(), "servo FR2_femur: overload", HwResult::kOk, false, "", "");
  EXPECT_EQ(h.level, hw::DiagLevel::kError);
  EXPECT_EQ(h.fault, GatewayFault::kHardware);
  EXPECT_NE(h.message.find("servo FR2_femur: overload"), std::string::npos) << h.message;
}

}  // namespace
}  // namespace hexapod::supervisor
