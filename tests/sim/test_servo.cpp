// The servo emulation alone: 10-bit units over 300 deg, latency, the shared position loop
// (compliance, punch, torque limit, Moving Speed, backlash) in joint space.
#include <cmath>

#include "hexapod/servo/units.hpp"
#include "hexapod/servo/position_loop.hpp"
#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/servo.hpp"
#include "sim_test_util.hpp"

namespace hexapod::sim::test {
namespace {

constexpr double kUnit = 300.0 / 1023.0 * 3.14159265358979323846 / 180.0;  // rad per position unit

// Backlash 0 unless asked: the loop's torque is then a function of the error alone.
servo::ServoControl no_backlash() {
  servo::ServoControl c;
  c.rx28.backlash_deg = c.rx64.backlash_deg = 0.0;
  return c;
}

const JointVector kZero{};

// Each joint's limit farthest from q = 0 (at least 45 deg away: far beyond margin + slope).
JointVector far_goal() {
  JointVector goal{};
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot().joint(k);
    goal[k] = std::abs(j.upper) > std::abs(j.lower) ? j.upper : j.lower;
  }
  return goal;
}

TEST(SimServo, QuantisesTo10BitsOver300Degrees) {
  const JointSpec& femur_right = robot().joint(4 * kJointsPerLeg + 1);  // FR2 femur, direction -1
  ASSERT_EQ(femur_right.direction, -1);
  for (const JointSpec* j : {&robot().joint(0), &femur_right}) {
    EXPECT_EQ(position_units(*j, 0.0 - j->zero_offset * j->direction), 512);
    for (double q = j->lower; q <= j->upper; q += 0.0123) {
      const double qq = quantize_position(*j, q);
      EXPECT_LE(std::abs(qq - q), 0.5 * kUnit + 1e-12);
      const double steps = (j->direction * qq + j->zero_offset) / kUnit;
      EXPECT_NEAR(steps, std::round(steps), 1e-9) << "not on the unit grid";
    }
  }
  EXPECT_EQ(position_units(robot().joint(0), 10.0), 1023);  // beyond the servo's range
  EXPECT_EQ(position_units(robot().joint(0), -10.0), 0);
}

TEST(SimServo, CommandArrivesOneLatencyLater) {
  const double dt = 0.001, latency = 0.01;
  ServoBank servos(robot(), no_backlash(), latency);
  JointVector q = stand();
  servos.reset(q);
  JointVector goal = q;
  goal[0] += 0.2;
  servos.write(targets(goal), 0.0);
  std::array<double, kJoints> torque{};
  double t = 0.0;
  for (int i = 0; i < 9; ++i, t += dt) {
    servos.step(t, dt, q, kZero, torque);
    EXPECT_NEAR(servos.goal(0), quantize_position(robot().joint(0), q[0]), 1e-12) << "at t = " << t;
  }
  servos.step(0.010, dt, q, kZero, torque);
  EXPECT_NEAR(servos.goal(0), quantize_position(robot().joint(0), goal[0]), 1e-12);
}

TEST(SimServo, JointTorqueIsTheSharedComplianceModelInTheJointsSense) {
  // One place: every joint's torque is stall torque x servo::compliance_torque of the 10-bit
  // error, times the joint's direction, for both servo types and both mounting senses.
  ServoBank servos(robot(), no_backlash(), 0.0);
  const JointVector q = stand();
  servos.reset(q);
  for (const double offset_units : {0.0, 1.0, 2.0, 8.0, 17.0, 40.0, -1.0, -5.0, -40.0}) {
    JointVector goal = q;
    for (std::size_t k = 0; k < kJoints; ++k) goal[k] = quantize_position(robot().joint(k), q[k]) + offset_units * kUnit;
    servos.write(targets(goal), 0.0);
    std::array<double, kJoints> torque{};
    servos.step(0.0, 0.001, q, kZero, torque);
    for (std::size_t k = 0; k < kJoints; ++k) {
      const JointSpec& j = robot().joint(k);
      const double e = position_units(j, servos.goal(k)) - std::round(servo_units(j, q[k]));
      const double expected = j.direction * j.max_torque * servo::compliance_torque(servo::ControlTable{}, e);
      EXPECT_NEAR(torque[k], expected, 1e-12) << j.name << " offset " << offset_units;
      // The offsets include errors inside the margin (0, +-1) and beyond margin + slope (+-40).
      EXPECT_TRUE(std::abs(e) > 1.0 || torque[k] == 0.0) << j.name << ": inside the margin, e = " << e;
      EXPECT_TRUE(std::abs(e) < 33.0 || std::abs(torque[k]) == j.max_torque) << j.name << ": saturated, e = " << e;
      EXPECT_TRUE(std::abs(e) <= 1.0 || torque[k] * (servos.goal(k) - q[k]) > 0.0) << j.name << ": towards the goal";
    }
  }
}

TEST(SimServo, TorqueLimitScalesEveryServo) {
  servo::ServoControl c = no_backlash();
  c.rx28.table.torque_limit = c.rx64.table.torque_limit = 512;
  ServoBank servos(robot(), c, 0.0);
  servos.reset(kZero);
  servos.write(targets(far_goal()), 0.0);
  std::array<double, kJoints> torque{};
  servos.step(0.0, 0.001, kZero, kZero, torque);
  for (std::size_t k = 0; k < kJoints; ++k)
    EXPECT_NEAR(std::abs(torque[k]), robot().joint(k).max_torque * 512.0 / 1023.0, 1e-12) << robot().joint(k).name;
}

TEST(SimServo, MovingSpeedProfileMovesTheSetpointAtThatSpeed) {
  servo::ServoControl c = no_backlash();
  c.rx28.table.moving_speed = c.rx64.table.moving_speed = 100;  // 11.1 rpm = 1.162 rad/s
  ServoBank servos(robot(), c, 0.0);
  servos.reset(kZero);
  const JointVector goal = far_goal();
  servos.write(targets(goal), 0.0);
  std::array<double, kJoints> torque{};
  const double dt = 0.001, speed = 100 * 0.111 * 2.0 * M_PI / 60.0;
  for (int i = 0; i < 50; ++i) servos.step(i * dt, dt, kZero, kZero, torque);
  for (std::size_t k = 0; k < kJoints; ++k)
    EXPECT_NEAR(servos.setpoint(k), std::copysign(speed * 50 * dt, goal[k]), 1e-9) << robot().joint(k).name;
  // Moving Speed 0 (the manual's "no speed control", the default): the set-point is the goal.
  ServoBank fast(robot(), no_backlash(), 0.0);
  fast.reset(kZero);
  fast.write(targets(goal), 0.0);
  fast.step(0.0, dt, kZero, kZero, torque);
  for (std::size_t k = 0; k < kJoints; ++k) EXPECT_NEAR(fast.setpoint(k), fast.goal(k), 1e-12);
}

TEST(SimServo, BacklashDelaysTheTorqueUntilTheGearMeshes) {
  servo::ServoControl c;  // robot.yaml's default play, 0.33 deg
  ServoBank servos(robot(), c, 0.0);
  servos.reset(kZero);
  JointVector goal{};
  goal[0] = 0.3;  // coxa, RX-28 at 360 deg/s: the motor side needs 0.165 / 360 s = 0.46 ms
  servos.write(targets(goal), 0.0);
  std::array<double, kJoints> torque{};
  const double dt = 1e-4;
  int first = -1;
  for (int i = 0; i < 20 && first < 0; ++i) {
    servos.step(i * dt, dt, kZero, kZero, torque);
    if (torque[0] != 0.0) first = i + 1;
  }
  EXPECT_NEAR(first * dt, 0.165 / 360.0, 1.5 * dt);
  EXPECT_DOUBLE_EQ(torque[0], robot().joint(0).direction * robot().joint(0).max_torque);
}

TEST(SimServo, GoalsBeyondJointLimitsAreClampedAndCounted) {
  ServoBank servos(robot(), no_backlash(), 0.0);
  servos.reset(JointVector{});
  JointVector goal{};
  goal[2] = robot().joint(2).upper + 1.0;
  servos.write(targets(goal), 0.0);
  std::array<double, kJoints> torque{};
  servos.step(0.0, 0.001, JointVector{}, kZero, torque);
  EXPECT_NEAR(servos.goal(2), quantize_position(robot().joint(2), robot().joint(2).upper), 1e-12);
  EXPECT_EQ(servos.clamped_goals(), 1u);
}

TEST(SimServo, TorqueOffRelaxes) {
  ServoBank servos(robot(), servo::ServoControl{}, 0.0);
  servos.reset(stand());
  hw::JointTargets off = targets(JointVector{});
  off.torque_enable = false;
  servos.write(off, 0.0);
  std::array<double, kJoints> torque{};
  torque.fill(1.0);
  servos.step(0.0, 0.001, stand(), kZero, torque);
  for (double tau : torque) EXPECT_EQ(tau, 0.0);
  EXPECT_FALSE(servos.torque_enabled());
}

TEST(SimServo, RefusesAControlTableOutsideTheManualsRanges) {
  servo::ServoControl c;
  c.rx64.table.cw_compliance_slope = 0;
  EXPECT_THROW(ServoBank(robot(), c, 0.0), SimError);
}

}  // namespace
}  // namespace hexapod::sim::test
