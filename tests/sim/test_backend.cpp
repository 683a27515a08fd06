// SimBackend through the hardware interface: servo limits, quantised readings, lockstep
// determinism, realtime stepping, IMU, overturn detection, bad commands.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/world.hpp"
#include "sim_test_util.hpp"

namespace hexapod::sim::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kUnit = 300.0 / 1023.0 * kDeg;

std::string diag_message(const SimBackend& sim) {
  std::vector<hw::DiagStatus> d;
  sim.diagnostics(d);
  return d.empty() ? std::string() : d.front().message;
}

TEST(SimBackend, ClosedBeforeStartAndAfterStop) {
  SimBackend sim(robot(), lockstep(0.0));
  hw::RobotState s;
  EXPECT_EQ(sim.read(0.0, s), hw::HwResult::kClosed);
  EXPECT_EQ(sim.write(targets(stand())), hw::HwResult::kClosed);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  EXPECT_EQ(sim.read(0.0, s), hw::HwResult::kOk);
  sim.stop();
  EXPECT_EQ(sim.read(0.0, s), hw::HwResult::kClosed);
  EXPECT_EQ(sim.world(), nullptr);
}

TEST(SimBackend, BadOptionsAreRejectedByName) {
  SimOptions o = lockstep(0.0);
  o.control_period = 0.0105;  // not a whole number of 1 ms steps
  try {
    SimBackend sim(robot(), o);
    FAIL() << "accepted";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("control_period"), std::string::npos) << e.what();
  }
  o = lockstep(0.0);
  o.gyro_noise = -1.0;
  EXPECT_THROW(SimBackend sim2(robot(), o), SimError);
}

TEST(SimBackend, LockstepAdvancesOneControlPeriodPerCommand) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  const double T = sim.options().control_period;
  ASSERT_EQ(sim.read(123.0, s), hw::HwResult::kOk);  // no command: no time passes, `now` is ignored
  EXPECT_EQ(s.stamp, 0.0);
  sim.write(targets(stand()));
  sim.read(0.0, s);
  EXPECT_NEAR(s.stamp, T, 1e-12);
  sim.write(targets(stand()));
  sim.write(targets(stand()));
  sim.read(0.0, s);
  EXPECT_NEAR(s.stamp, 3 * T, 1e-12);
  sim.write(targets(stand()));
  EXPECT_EQ(sim.advance(0.05), hw::HwResult::kOk);  // consumes the pending period
  sim.read(0.0, s);
  EXPECT_NEAR(s.stamp, 3 * T + 0.05, 1e-12);
  EXPECT_EQ(sim.telemetry().steps, 80u);
}

TEST(SimBackend, RealtimeFollowsTheCallersClockWithBoundedCatchUp) {
  SimOptions o = lockstep(0.0);
  o.mode = StepMode::kRealtime;
  SimBackend sim(robot(), o);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  sim.read(1000.0, s);  // fixes the epoch
  EXPECT_NEAR(sim.sim_time(), 0.0, 1e-12);
  sim.read(1000.05, s);
  EXPECT_NEAR(sim.sim_time(), 0.05, 1e-9);
  EXPECT_NEAR(s.stamp, 1000.05, 1e-9);
  sim.read(1010.0, s);  // the caller stalled for 10 s: at most max_catch_up is simulated
  EXPECT_NEAR(sim.sim_time(), 0.05 + o.max_catch_up, 1e-9);
  EXPECT_EQ(sim.advance(0.01), hw::HwResult::kFault);
}

TEST(SimBackend, ReportedPositionsAreQuantised) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  for (int i = 0; i < 20; ++i) {
    sim.write(targets(stand()));
    sim.read(0.0, s);
  }
  const mjData* d = sim.world()->data();
  int differ = 0;
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot().joint(k);
    const double steps = (j.direction * s.position[k] + j.zero_offset) / kUnit;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << j.name;
    const double q_true = d->qpos[sim.world()->qpos_adr(k)];
    EXPECT_LE(std::abs(s.position[k] - q_true), 0.5 * kUnit + 1e-12) << j.name;
    differ += s.position[k] != q_true;
  }
  EXPECT_GT(differ, 0);
}

TEST(SimBackend, ActuatorTorqueStaysWithinTheServoLimitOnACommandedJump) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  JointVector jump = stand();
  for (std::size_t i = 0; i < kLegs; ++i) {  // every femur to its upper limit at once
    const JointSpec& f = robot().legs[i].joints[1];
    jump[i * kJointsPerLeg + 1] = f.upper;
  }
  hw::RobotState s;
  std::array<bool, kJoints> saturated{};
  for (int i = 0; i < 50; ++i) {
    sim.write(targets(jump));
    sim.read(0.0, s);
    const mjData* d = sim.world()->data();
    for (std::size_t k = 0; k < kJoints; ++k) {
      const double limit = robot().joint(k).max_torque;
      EXPECT_LE(std::abs(s.effort[k]), limit + 1e-12) << robot().joint(k).name;
      EXPECT_LE(std::abs(d->actuator_force[sim.world()->actuator(k)]), limit + 1e-12);
      saturated[k] = saturated[k] || std::abs(s.effort[k]) >= limit - 1e-9;
    }
  }
  for (std::size_t i = 0; i < kLegs; ++i) EXPECT_TRUE(saturated[i * kJointsPerLeg + 1]) << "femur " << i << " never at its limit";
}

TEST(SimBackend, CommandTakesEffectOneControlPeriodLater) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  for (int i = 0; i < 30; ++i) {  // settle
    sim.write(targets(stand()));
    sim.read(0.0, s);
  }
  const double before = sim.world()->data()->qpos[sim.world()->qpos_adr(0)];
  JointVector moved = stand();
  moved[0] += 0.3;  // FL1 coxa
  sim.write(targets(moved));
  sim.read(0.0, s);
  const double after_one = sim.world()->data()->qpos[sim.world()->qpos_adr(0)];
  EXPECT_LT(std::abs(after_one - before), 0.2 * kUnit);  // still the old goal during the first period
  sim.write(targets(moved));
  sim.read(0.0, s);
  const double after_two = sim.world()->data()->qpos[sim.world()->qpos_adr(0)];
  EXPECT_GT(after_two - before, 0.002);  // moving now (the servo's lag is about 16 ms)
  // ...and no faster than the servo's speed limit allows.
  EXPECT_LT(after_two - before, robot().joint(0).max_velocity * sim.options().control_period + 1e-9);
}

TEST(SimBackend, LockstepIsDeterministicForASeed) {
  auto run = [](std::uint64_t seed, std::vector<hw::RobotState>& states, SimTelemetry& last) {
    SimBackend sim(robot(), lockstep(10.0, seed));
    ASSERT_EQ(sim.start(), hw::HwResult::kOk);
    const JointVector q0 = stand();
    for (int i = 0; i < 150; ++i) {
      JointVector q = q0;
      for (std::size_t k = 0; k < kJoints; k += kJointsPerLeg) q[k] += 0.2 * std::sin(0.1 * i + static_cast<double>(k));
      sim.write(targets(q));
      hw::RobotState s;
      sim.read(0.0, s);
      states.push_back(s);
    }
    sim.telemetry(last);
  };
  std::vector<hw::RobotState> a, b, c;
  SimTelemetry ta, tb, tc;
  run(11, a, ta);
  run(11, b, tb);
  run(12, c, tc);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << "step " << i;
    EXPECT_EQ(a[i].velocity, b[i].velocity) << "step " << i;
    EXPECT_EQ(a[i].effort, b[i].effort) << "step " << i;
    EXPECT_EQ(a[i].imu.orientation, b[i].imu.orientation) << "step " << i;
    EXPECT_EQ(a[i].imu.angular_velocity, b[i].imu.angular_velocity) << "step " << i;
    EXPECT_EQ(a[i].imu.linear_acceleration, b[i].imu.linear_acceleration) << "step " << i;
  }
  EXPECT_EQ(ta.body_position, tb.body_position);
  EXPECT_EQ(ta.body_orientation, tb.body_orientation);
  // Another seed: the same physics, other IMU noise.
  EXPECT_EQ(ta.body_position, tc.body_position);
  EXPECT_NE(a.back().imu.gamma, c.back().imu.gamma);
}

TEST(SimBackend, ImuReadsTheSlopeWithTheConfiguredNoise) {
  SimOptions o = lockstep(26.0);
  SimBackend sim(robot(), o);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  for (int i = 0; i < 50; ++i) {
    sim.write(targets(stand()));
    sim.read(0.0, s);
  }
  const int n = 400;
  double sum = 0.0, sum2 = 0.0, beta = 0.0, ay = 0.0, az = 0.0, gx = 0.0;
  for (int i = 0; i < n; ++i) {
    sim.write(targets(stand()));
    sim.read(0.0, s);
    ASSERT_TRUE(s.imu.valid);
    sum += s.imu.gamma;
    sum2 += s.imu.gamma * s.imu.gamma;
    beta += s.imu.beta / n;
    ay += s.imu.linear_acceleration[1] / n;
    az += s.imu.linear_acceleration[2] / n;
    gx += s.imu.angular_velocity[0] / n;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 26.0 * kDeg, 0.5 * kDeg);  // facing uphill: a rotation about X (Eq. 7's gamma)
  EXPECT_NEAR(beta, 0.0, 0.5 * kDeg);
  EXPECT_NEAR(sd, o.imu_angle_noise, 0.25 * o.imu_angle_noise);
  EXPECT_NEAR(ay, 9.81 * std::sin(26.0 * kDeg), 0.05);  // gravity seen by the accelerometer
  EXPECT_NEAR(az, 9.81 * std::cos(26.0 * kDeg), 0.05);
  EXPECT_NEAR(gx, 0.0, 0.005);
  // The quaternion is the same attitude as the angles: R_p = Rz(phi) Ry(beta) Rx(gamma).
  const Eigen::Quaterniond q(s.imu.orientation[0], s.imu.orientation[1], s.imu.orientation[2], s.imu.orientation[3]);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(s.imu.phi, Vec3::UnitZ()) * Eigen::AngleAxisd(s.imu.beta, Vec3::UnitY()) *
                             Eigen::AngleAxisd(s.imu.gamma, Vec3::UnitX())).toRotationMatrix();
  EXPECT_LT((q.toRotationMatrix() - R).norm(), 1e-12);
}

TEST(SimBackend, SideSlopeIsARotationAboutY) {
  SimOptions o = lockstep(20.0);
  o.slope_direction_deg = 90.0;  // uphill to the robot's left
  o.imu_angle_noise = 0.0;
  SimBackend sim(robot(), o);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  for (int i = 0; i < 50; ++i) {
    sim.write(targets(stand()));
    sim.read(0.0, s);
  }
  EXPECT_NEAR(s.imu.beta, 20.0 * kDeg, 0.5 * kDeg);  // left side up: Eq. 7's beta
  EXPECT_NEAR(s.imu.gamma, 0.0, 0.5 * kDeg);
  EXPECT_NEAR(s.imu.phi, 0.0, 0.5 * kDeg);  // the heading is kept
  EXPECT_LT(sim.telemetry().tilt_deg, 2.0);
}

TEST(SimBackend, FeetReportContactWhileStanding) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  hw::RobotState s;
  for (int i = 0; i < 20; ++i) {
    sim.write(targets(stand()));
    sim.read(0.0, s);
  }
  EXPECT_TRUE(s.contact_known);
  for (std::size_t i = 0; i < kLegs; ++i) EXPECT_TRUE(s.foot_contact[i]) << robot().legs[i].name;
  // Lift FL1 (femur up): its foot leaves the ground, the others stay.
  JointVector lift = stand();
  lift[1] += 0.5;
  for (int i = 0; i < 40; ++i) {
    sim.write(targets(lift));
    sim.read(0.0, s);
  }
  EXPECT_FALSE(s.foot_contact[0]);
  for (std::size_t i = 1; i < kLegs; ++i) EXPECT_TRUE(s.foot_contact[i]) << robot().legs[i].name;
}

TEST(SimBackend, NonFiniteCommandIsRejectedAndNamed) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  JointVector bad = stand();
  bad[7] = std::nan("");
  EXPECT_EQ(sim.write(targets(bad)), hw::HwResult::kFault);  // the same contract as the Dynamixel backend
  EXPECT_NE(diag_message(sim).find(robot().joint(7).name), std::string::npos) << diag_message(sim);
  hw::RobotState s;
  EXPECT_EQ(sim.read(0.0, s), hw::HwResult::kOk);
  EXPECT_EQ(s.stamp, 0.0);  // a rejected command does not advance lockstep time
}

// Runs a standing robot on the given options until read() fails or `seconds` pass.
hw::HwResult run_until_fault(SimBackend& sim, const JointVector& q, double seconds) {
  hw::RobotState s;
  const int n = static_cast<int>(seconds / sim.options().control_period);
  for (int i = 0; i < n; ++i) {
    sim.write(targets(q));
    const hw::HwResult r = sim.read(0.0, s);
    if (r != hw::HwResult::kOk) return r;
  }
  return hw::HwResult::kOk;
}

TEST(SimBackend, TipsOverOn50DegreesAndSaysSo) {
  SimOptions o = lockstep(50.0);
  o.foot_friction = 1.5;  // > tan(50 deg): it must tip, not slide
  SimBackend sim(robot(), o);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  EXPECT_EQ(run_until_fault(sim, stand(), 4.0), hw::HwResult::kFault);
  const SimTelemetry t = sim.telemetry();
  EXPECT_TRUE(t.overturned);
  const std::string msg = diag_message(sim);
  EXPECT_NE(msg.find("overturned"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tilt"), std::string::npos) << msg;
  std::printf("50 deg: %s\n", msg.c_str());
  hw::RobotState s;
  EXPECT_EQ(sim.read(0.0, s), hw::HwResult::kFault);  // latched
}

TEST(SimBackend, FoldingTheLeftLegsOverturnsTheRobot) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  EXPECT_EQ(run_until_fault(sim, stand(), 0.5), hw::HwResult::kOk);
  EXPECT_FALSE(sim.telemetry().overturned);
  JointVector fold = stand();
  for (std::size_t i = 0; i < 3; ++i) {  // FL1..FL3 made short: femur straight down, tibia folded up
    fold[i * kJointsPerLeg + 1] = robot().legs[i].joints[1].lower;
    fold[i * kJointsPerLeg + 2] = robot().legs[i].joints[2].lower;
  }
  EXPECT_EQ(run_until_fault(sim, fold, 4.0), hw::HwResult::kFault);
  const SimTelemetry t = sim.telemetry();
  EXPECT_TRUE(t.overturned);
  std::printf("folded: %s\n", diag_message(sim).c_str());
}

TEST(SimBackend, BodyOnTheGroundCountsAsOverturned) {
  SimBackend sim(robot(), lockstep(0.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  JointVector up = stand();
  for (std::size_t i = 0; i < kLegs; ++i) {  // every leg raised: the robot drops flat on its belly
    up[i * kJointsPerLeg + 1] = robot().legs[i].joints[1].upper;
    up[i * kJointsPerLeg + 2] = robot().legs[i].joints[2].upper;
  }
  EXPECT_EQ(run_until_fault(sim, up, 3.0), hw::HwResult::kFault);
  EXPECT_EQ(sim.telemetry().cause, OverturnCause::kBodyContact);
  EXPECT_LT(sim.telemetry().tilt_deg, 45.0);
  EXPECT_NE(diag_message(sim).find("overturned (body touches the ground)"), std::string::npos) << diag_message(sim);
}

TEST(SimBackend, StandingIsNotOverturned) {
  SimBackend sim(robot(), lockstep(26.0));
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  EXPECT_EQ(run_until_fault(sim, stand(), 1.0), hw::HwResult::kOk);
  EXPECT_EQ(diag_message(sim), "running");
}

}  // namespace
}  // namespace hexapod::sim::test
