#include <gtest/gtest.h>

#include <limits>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/hw/loopback.hpp"

namespace hexapod::hw {
namespace {

TEST(Loopback, CommandsBecomeMeasurementsOnePeriodLater) {
  const RobotModel m = load_robot_model(std::string(HEXAPOD_CONFIG_DIR) + "/robot.yaml");
  auto hw = make_loopback_backend(m, {0.1, -0.05});
  ASSERT_EQ(hw->start(), HwResult::kOk);
  RobotState s;
  ASSERT_EQ(hw->read(0.0, s), HwResult::kOk);
  JointVector stand{};
  standing_pose(m, stand);
  EXPECT_EQ(s.position, stand);
  EXPECT_DOUBLE_EQ(s.imu.gamma, 0.1);
  EXPECT_DOUBLE_EQ(s.imu.beta, -0.05);
  JointTargets t;
  t.position = stand;
  t.position[4] += 0.1;
  ASSERT_EQ(hw->write(t), HwResult::kOk);
  ASSERT_EQ(hw->read(0.02, s), HwResult::kOk);
  EXPECT_DOUBLE_EQ(s.position[4], stand[4] + 0.1);
  EXPECT_NEAR(s.velocity[4], 0.1 / 0.02, 1e-9);
  EXPECT_EQ(s.seq, 2u);
  t.torque_enable = false;  // relaxed: nothing moves
  t.position[4] = 0.0;
  hw->write(t);
  hw->read(0.04, s);
  EXPECT_DOUBLE_EQ(s.position[4], stand[4] + 0.1);
}

// The result contract every backend keeps (hw/hardware.hpp): the sim and the Dynamixel backend
// have the same test in tests/sim and tests/dynamixel.
TEST(Loopback, ANonFiniteGoalIsRefusedWithAFaultAndNothingMoves) {
  const RobotModel m = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  auto hw = make_loopback_backend(m, {});
  ASSERT_EQ(hw->start(), HwResult::kOk);
  RobotState s;
  ASSERT_EQ(hw->read(0.0, s), HwResult::kOk);
  const JointVector before = s.position;
  JointTargets t;
  t.position = before;
  t.position[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(hw->write(t), HwResult::kFault);
  ASSERT_EQ(hw->read(0.02, s), HwResult::kOk);
  EXPECT_EQ(s.position, before);
}

}  // namespace
}  // namespace hexapod::hw
