// The control's policy without DDS: repeated stamps, dt from the stamps, the walk lease and its
// renewals, cmd_vel and its lease starts, the hardware fault latch from the gateway's status and
// from a second gateway's sensor writers, the fault priority of the GaitState and the verdict
// throttle. Times and stamps are given, so nothing here waits.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hexapod/supervisor/control_supervisor.hpp"
#include "robot.hpp"

namespace hexapod::supervisor {
namespace {

constexpr double T = 0.02;
constexpr std::int64_t kT_ns = 20'000'000;

class Supervisor : public ::testing::Test {
 protected:
  Supervisor() : sup_(hexapod::test::robot(), ControllerMode::kLinearSmall, nullptr, {}, {T, true, 2.0}) {
    standing_pose(hexapod::test::robot(), q_);
  }
  // One period of the loop: the IMU of the period, then its joint state (lockstep order).
  ControlSupervisor::Answer period(int k) {
    const double now = T * k;
    now_ = now;
    sup_.imu(now, now, 0.0, 0.0);
    const auto a = sup_.joint_state(now, k * kT_ns, q_, goal_, s_);
    q_ = goal_;
    return a;
  }
  std::string command(GaitCommandType type, double lease = kDefaultWalkLease, std::uint32_t id = 1, bool renew = false) {
    GaitRequest r;
    r.type = type;
    r.renew = renew;
    r.params = {0.04, 0.03, 1.6};
    r.controller = ControllerMode::kLinearSmall;
    r.lease = lease;
    Refusal kind = Refusal::kNone;
    return sup_.command(now_, id, r, "", kind);
  }
  std::string renew(std::uint32_t id, double lease = kDefaultWalkLease) { return command(GaitCommandType::kWalk, lease, id, true); }

  ControlSupervisor sup_;
  double now_ = 0.0;  // s: the last period's
  JointVector q_{}, goal_{};
  Stability s_;
};

TEST_F(Supervisor, ARepeatedStampIsAnsweredWithoutASecondTick) {
  ASSERT_EQ(period(0), ControlSupervisor::Answer::kTicked);
  ASSERT_EQ(period(1), ControlSupervisor::Answer::kTicked);
  const JointVector before = goal_;
  EXPECT_EQ(sup_.joint_state(T, kT_ns, q_, goal_, s_), ControlSupervisor::Answer::kRepeated);
  EXPECT_EQ(goal_, before);
  EXPECT_EQ(sup_.ticks(), 2u);
  EXPECT_EQ(sup_.repeated_states(), 1u);
}

TEST_F(Supervisor, TheRobotClockSumsTheStampStepsAndAJumpCountsOnePeriod) {
  period(0);                  // the first: one period
  period(1);
  period(3);                  // a state lost: two periods
  sup_.joint_state(0.08, 3 * kT_ns + 5'000'000'000, q_, goal_, s_);  // a 5 s jump (a restarted gateway): one period
  EXPECT_NEAR(sup_.robot_time(), 5 * T, 1e-12);
}

TEST_F(Supervisor, AWalkLeaseRunsOutAndStops) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.5, 2), "");
  int k = 0;
  for (; k < 24; ++k) period(k);  // 0.48 s
  EXPECT_EQ(sup_.leases_expired(), 0u);
  for (; k < 27; ++k) period(k);
  EXPECT_EQ(sup_.leases_expired(), 1u);  // the STOP is in: the gait ends its cycle at the next safe phase
  // Anything but WALK ends a lease: a STAND accepted after a WALK never expires.
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.5, 3), "");
  ASSERT_EQ(command(GaitCommandType::kStop, kDefaultWalkLease, 4), "");
  for (; k < 100; ++k) period(k);
  EXPECT_EQ(sup_.leases_expired(), 1u);
}

TEST_F(Supervisor, CmdVelWalksAtTheTwistAndAZeroTwistOrANonFiniteComponentDoesNot) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  for (int k = 0; k < 5; ++k) period(k);
  Refusal kind = Refusal::kNone;
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, false, kind), "cmd_vel: a component is not finite");
  EXPECT_EQ(sup_.core().gait().phase(), GaitPhase::kStand);
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind), "");
  EXPECT_TRUE(sup_.core().gait().params().by_velocity);
  EXPECT_DOUBLE_EQ(sup_.core().gait().params().twist.vx, 0.02);
  EXPECT_NE(sup_.cmd_vel(now_, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, true, kind), "");  // the gait refuses it
  EXPECT_EQ(sup_.cmd_vel(now_, 0.0, 0.0, 0.0, true, kind), "");  // STOP
  // A cmd_vel walk lives kCmdVelTimeout unless renewed.
  for (int k = 5; k < 5 + static_cast<int>(kCmdVelTimeout / T) + 2; ++k) period(k);
  EXPECT_EQ(sup_.leases_expired(), 0u);  // the zero Twist had ended the lease already
}

TEST_F(Supervisor, TheGatewaysErrorLatchesAHardwareFaultThatRefusesStandAndWalkUntilItClears) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  period(0);
  EXPECT_TRUE(sup_.gateway_status(true, "servo FR2_femur: overload"));
  EXPECT_FALSE(sup_.gateway_status(true, "servo FR2_femur: overload"));  // the same: no change
  EXPECT_TRUE(sup_.hardware_fault());
  EXPECT_STREQ(sup_.fault_reason(), "gateway: servo FR2_femur: overload");
  EXPECT_TRUE(sup_.changed());
  EXPECT_EQ(command(GaitCommandType::kWalk, kDefaultWalkLease, 2), "hardware fault: gateway: servo FR2_femur: overload");
  Refusal kind = Refusal::kNone;
  EXPECT_NE(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind), "");
  EXPECT_EQ(kind, Refusal::kHardwareFault);
  const GaitReport r = sup_.report();
  EXPECT_STREQ(r.fault, "gateway: servo FR2_femur: overload");
  EXPECT_EQ(r.last_command_id, 2u);
  EXPECT_FALSE(r.last_accepted);
  EXPECT_FALSE(sup_.changed());  // reported
  EXPECT_TRUE(sup_.gateway_status(false, "joint commands: active"));
  EXPECT_FALSE(sup_.hardware_fault());
  EXPECT_EQ(command(GaitCommandType::kStand, kDefaultWalkLease, 3), "");
}

TEST_F(Supervisor, MissingImuIsASensorFaultAndTheHardwareFaultComesFirst) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  period(0);
  for (int k = 1; k < 6; ++k) sup_.joint_state(T * k, k * kT_ns, q_, goal_, s_);  // no IMU for 5 periods (lockstep: stamps)
  EXPECT_EQ(sup_.sensor_fault(), SensorFault::kImu);
  EXPECT_STREQ(sup_.fault_reason(), "IMU missed its deadline");
  sup_.gateway_status(true, "bus: closed");
  EXPECT_STREQ(sup_.fault_reason(), "gateway: bus: closed");
  // Data back: the sensor fault clears, the hardware one stays.
  sup_.imu(6 * T, 6 * T, 0.0, 0.0);
  sup_.joint_state(6 * T, 6 * kT_ns, q_, goal_, s_);
  EXPECT_TRUE(sup_.watch_sensors(6 * T));
  EXPECT_EQ(sup_.sensor_fault(), SensorFault::kNone);
  EXPECT_STREQ(sup_.fault_reason(), "gateway: bus: closed");
}

TEST_F(Supervisor, AStormOfCommandsGetsOneVerdictAPeriodCarryingTheLatest) {
  command(GaitCommandType::kStand, kDefaultWalkLease, 1);
  EXPECT_TRUE(sup_.verdict_due(0.0));
  sup_.report();
  command(GaitCommandType::kStand, kDefaultWalkLease, 2);
  command(GaitCommandType::kWalk, kDefaultWalkLease, 3);
  EXPECT_FALSE(sup_.verdict_due(0.01));     // within the period of the last one
  EXPECT_TRUE(sup_.verdict_due(0.02));
  EXPECT_EQ(sup_.report().last_command_id, 3u);
  EXPECT_FALSE(sup_.verdict_due(1.0));      // nothing pending
}

// A RENEW of the running walk's id extends its lease and changes nothing else; a walk with
// renewals keeps walking, and the lease runs out one lease after the last renewal.
TEST_F(Supervisor, RenewalsExtendTheRunningWalkAndItStopsOneLeaseAfterTheLast) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.5, 7), "");
  int k = 0;
  for (; k < 100; ++k) {  // 2 s: four leases' worth, renewed every 0.2 s
    period(k);
    if (k % 10 == 9) {
      ASSERT_EQ(renew(7, 0.5), "") << "at " << now_ << " s";
    }
  }
  EXPECT_EQ(sup_.leases_expired(), 0u);
  EXPECT_EQ(sup_.renewals(), 10u);
  EXPECT_TRUE(sup_.core().gait().walking());
  for (; k < 124; ++k) period(k);  // 0.48 s after the last renewal (at 1.98 s)
  EXPECT_EQ(sup_.leases_expired(), 0u);
  for (; k < 128; ++k) period(k);
  EXPECT_EQ(sup_.leases_expired(), 1u);
}

// A renewal never restarts a walk: not after a STOP, not after its lease ran out, not with an
// id the control service never accepted (a sender of a walk before this control restarted).
TEST_F(Supervisor, ARenewalOfAWalkThatIsNotRunningIsRefused) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  EXPECT_NE(renew(9), "");  // never walked
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.5, 9), "");
  EXPECT_NE(renew(10), "");  // another id
  EXPECT_EQ(renew(9), "");
  ASSERT_EQ(command(GaitCommandType::kStop, kDefaultWalkLease, 11), "");
  const std::string why = renew(9);
  EXPECT_NE(why.find("no walk with this id is running"), std::string::npos) << why;
  int k = 0;
  for (; k < 200 && sup_.core().gait().phase() != GaitPhase::kStand; ++k) period(k);
  ASSERT_EQ(sup_.core().gait().phase(), GaitPhase::kStand);
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.2, 12), "");
  const int end = k + 20;
  for (; k < end; ++k) period(k);  // 0.4 s: the lease ran out
  EXPECT_EQ(sup_.leases_expired(), 1u);
  EXPECT_NE(renew(12), "");
}

// The lease is on the caller's clock, not the robot's: joint states whose stamps advance 10 ms a
// period while 20 ms pass (a lockstep simulation at half speed) end a 0.5 s walk after 0.5 s.
TEST_F(Supervisor, TheLeaseRunsOnTheCallersClockNotTheStamps) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  ASSERT_EQ(command(GaitCommandType::kWalk, 0.5, 3), "");
  int k = 0;
  for (; k < 27; ++k) {
    now_ = T * k;
    sup_.imu(now_, now_, 0.0, 0.0);
    sup_.joint_state(now_, k * kT_ns / 2, q_, goal_, s_);
    q_ = goal_;
  }
  EXPECT_EQ(sup_.leases_expired(), 1u);
  EXPECT_LT(sup_.robot_time(), 0.3);
}

TEST_F(Supervisor, ACmdVelLeaseStartIsToldOnceUntilTheLeaseEnds) {
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  for (int k = 0; k < 5; ++k) period(k);
  Refusal kind = Refusal::kNone;
  bool started = false;
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind, &started), "");
  EXPECT_TRUE(started);
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind, &started), "");  // a renewal
  EXPECT_FALSE(started);
  // Silent past the lease: it runs out, the next Twist starts a new one.
  int k = 5;
  for (; k < 5 + static_cast<int>(kCmdVelTimeout / T) + 2; ++k) period(k);
  ASSERT_EQ(sup_.leases_expired(), 1u);
  for (; k < 200 && sup_.core().gait().phase() != GaitPhase::kStand; ++k) period(k);
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind, &started), "");
  EXPECT_TRUE(started);
  // A gait command's WALK takes the lease over: the next Twist starts a cmd_vel lease again.
  ASSERT_EQ(command(GaitCommandType::kWalk, kDefaultWalkLease, 2), "");
  EXPECT_EQ(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind, &started), "");
  EXPECT_TRUE(started);
  EXPECT_EQ(sup_.cmd_vel(now_, 0.0, 0.0, 0.0, true, kind, &started), "");  // a STOP starts nothing
  EXPECT_FALSE(started);
}

// One gateway per robot: the shell passes each sample's writer; two at once hold the gait.
TEST_F(Supervisor, ASecondGatewaysSensorWritersLatchAHardwareFaultNamingBothUntilOneIsLeft) {
  const SensorWriters::Key a{1, 15, 1}, b{1, 15, 2};
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  int k = 0;
  auto both = [&](int n) {  // n periods of two gateways, their samples interleaved
    for (const int end = k + n; k < end; ++k) {
      for (const auto& w : {a, b}) {
        if (sup_.sensor_writer(SensorStream::kJointStates, w, k * T))
          sup_.name_writer(SensorStream::kJointStates, w, w == a ? "gateway A" : "gateway B");
        sup_.sensor_writer(SensorStream::kImu, w, k * T);
      }
      period(k);
      sup_.watch_writers(k * T);
    }
  };
  both(3);
  ASSERT_TRUE(sup_.writers_fault());
  EXPECT_TRUE(sup_.changed());
  EXPECT_EQ(sup_.core().gait().phase(), GaitPhase::kHold);
  EXPECT_NE(sup_.writers_reason().find("2 joint_states writers: gateway A, gateway B"), std::string::npos)
      << sup_.writers_reason();
  EXPECT_NE(sup_.writers_reason().find("imu writers"), std::string::npos) << sup_.writers_reason();
  EXPECT_EQ(std::string(sup_.fault_reason()), sup_.writers_reason());
  const std::string refused = command(GaitCommandType::kStand, kDefaultWalkLease, 2);
  EXPECT_EQ(refused, "hardware fault: " + sup_.writers_reason());
  Refusal kind = Refusal::kNone;
  EXPECT_NE(sup_.cmd_vel(now_, 0.02, 0.0, 0.0, true, kind), "");
  EXPECT_EQ(kind, Refusal::kHardwareFault);
  EXPECT_EQ(command(GaitCommandType::kStop, kDefaultWalkLease, 3), "");  // STOP and RELAX pass
  // B is stopped: A alone for the window clears the fault; the hold ends on a new command.
  bool cleared = false;
  for (const int end = k + static_cast<int>(SensorWriters::kWindow / T) + 3; k < end; ++k) {
    sup_.sensor_writer(SensorStream::kJointStates, a, k * T);
    sup_.sensor_writer(SensorStream::kImu, a, k * T);
    period(k);
    cleared = sup_.watch_writers(k * T) || cleared;
  }
  EXPECT_TRUE(cleared);
  EXPECT_FALSE(sup_.writers_fault());
  EXPECT_EQ(command(GaitCommandType::kStand, kDefaultWalkLease, 4), "");
}

TEST_F(Supervisor, ARestartedGatewayIsNotASecondWriter) {
  const SensorWriters::Key old_gw{1, 15, 1}, new_gw{1, 15, 2};
  ASSERT_EQ(command(GaitCommandType::kStand), "");
  for (int k = 0; k < 100; ++k) {
    const auto& w = k < 50 ? old_gw : new_gw;
    sup_.sensor_writer(SensorStream::kJointStates, w, k * T);
    sup_.sensor_writer(SensorStream::kImu, w, k * T);
    period(k);
    EXPECT_FALSE(sup_.watch_writers(k * T)) << k;
  }
  EXPECT_EQ(command(GaitCommandType::kStand, kDefaultWalkLease, 2), "");
}

}  // namespace
}  // namespace hexapod::supervisor
