// The control service's fault handling without DDS: when missing data is a fault (real time and
// lockstep), and which commands a fault refuses.
#include <gtest/gtest.h>

#include "hexapod/supervisor/sensor_watch.hpp"

namespace hexapod::supervisor {
namespace {

constexpr double T = 0.02;

TEST(SensorWatch, NothingYetIsNoFaultAndTheFirstImuGetsThreePeriodsFromTheFirstJointState) {
  SensorWatch w(T, false, 2.0);
  EXPECT_EQ(w.check(10.0), SensorFault::kNone);  // not started
  w.joint_state(1.0, 1.0);
  EXPECT_EQ(w.check(1.05), SensorFault::kNone);
  w.joint_state(1.06, 1.06);
  EXPECT_EQ(w.check(1.08), SensorFault::kImu);  // 80 ms since the first joint state, no IMU
  w.imu(1.08, 1.08);
  EXPECT_EQ(w.check(1.09), SensorFault::kNone);
}

TEST(SensorWatch, RealTimeAGapOfThreeAndAHalfPeriodsOnTheWallClockIsAFault) {
  SensorWatch w(T, false, 2.0);
  w.joint_state(0.0, 0.0);
  w.imu(0.0, 0.0);
  EXPECT_EQ(w.check(0.069), SensorFault::kNone);
  EXPECT_EQ(w.check(0.071), SensorFault::kJointStates);  // joint states first
  w.joint_state(0.08, 0.08);
  EXPECT_EQ(w.check(0.08), SensorFault::kImu);
}

TEST(SensorWatch, LockstepJudgesTheImuOnTheStampsAndJointStatesAfterTheTimeout) {
  SensorWatch w(T, true, 1.0);
  w.joint_state(0.0, 0.0);
  w.imu(0.0, 0.0);
  // The host stalls 0.5 s: no fault, the simulation stood still.
  EXPECT_EQ(w.check(0.5), SensorFault::kNone);
  w.joint_state(0.5, 0.02);
  w.imu(0.5, 0.02);
  EXPECT_EQ(w.check(0.5), SensorFault::kNone);
  // Stamps advance 4 periods without an IMU sample: a fault, however fast the wall clock runs.
  for (int k = 2; k <= 6; ++k) w.joint_state(0.5 + 1e-4 * k, k * T);
  EXPECT_EQ(w.check(0.501), SensorFault::kImu);
  // And a gateway silent past the timeout.
  EXPECT_EQ(w.check(1.6), SensorFault::kJointStates);
}

TEST(Admission, FaultsRefuseStandAndWalkOnlyAndTheHardwareFaultComesFirst) {
  EXPECT_EQ(admission(GaitCommandType::kWalk, false, SensorFault::kNone), Refusal::kNone);
  EXPECT_EQ(admission(GaitCommandType::kWalk, true, SensorFault::kImu), Refusal::kHardwareFault);
  EXPECT_EQ(admission(GaitCommandType::kStand, false, SensorFault::kJointStates), Refusal::kSensorMissing);
  EXPECT_EQ(admission(GaitCommandType::kStop, true, SensorFault::kImu), Refusal::kNone);
  EXPECT_EQ(admission(GaitCommandType::kRelax, true, SensorFault::kImu), Refusal::kNone);
}

}  // namespace
}  // namespace hexapod::supervisor
