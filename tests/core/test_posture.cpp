#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "hexapod/core/control_core.hpp"
#include "hexapod/core/posture.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

TEST(Posture, LinearPdIntegratesEquations13And14) {
  PostureController c(ControllerMode::kLinearSmall, nullptr);
  const double dt = 0.01;
  for (int k = 0; k < 100; ++k) c.update(Eigen::Vector2d(0.010, -0.004), dt, true);  // 10 mm, -4 mm for 1 s
  // Constant error: de = 0, so theta_c = K_p * e * t = 0.2 deg/s/mm * 10 mm * 1 s = 2 deg.
  EXPECT_NEAR(c.theta_c_x(), 2.0 * M_PI / 180, 1e-9);
  EXPECT_NEAR(c.theta_c_y(), -0.3 * 4.0 * M_PI / 180, 1e-9);
  EXPECT_NEAR(c.delta_theta().x(), 0.2 * 10.0, 1e-9);
  // A rising error adds K_d * de once the filtered rate settles.
  PostureController d(ControllerMode::kLinearLarge, nullptr, PostureOptions{1e-9, 1.0});
  d.update(Eigen::Vector2d(0.0, 0.0), dt, true);
  d.update(Eigen::Vector2d(0.0, 0.001), dt, true);  // de_y = 100 mm/s
  EXPECT_NEAR(d.delta_theta().y(), 0.5 * 1.0 + 0.05 * 100.0, 1e-6);
}

TEST(Posture, HoldsWhileInactiveAndIgnoresBadInput) {
  PostureController c(ControllerMode::kLinearLarge, nullptr);
  for (int k = 0; k < 10; ++k) c.update(Eigen::Vector2d(0.01, 0.01), 0.01, true);
  const double x = c.theta_c_x();
  EXPECT_GT(x, 0.0);
  for (int k = 0; k < 10; ++k) c.update(Eigen::Vector2d(0.01, 0.01), 0.01, false);
  EXPECT_EQ(c.theta_c_x(), x);
  c.update(Eigen::Vector2d(NAN, 0.0), 0.01, true);
  EXPECT_EQ(c.theta_c_x(), x);
  c.update(Eigen::Vector2d(0.01, 0.0), -1.0, true);
  EXPECT_EQ(c.theta_c_x(), x);
  PostureController none(ControllerMode::kNone, nullptr);
  none.update(Eigen::Vector2d(0.01, 0.01), 0.01, true);
  EXPECT_EQ(none.theta_c_x(), 0.0);
  PostureController sat(ControllerMode::kLinearLarge, nullptr, PostureOptions{0.05, 0.1});
  for (int k = 0; k < 10000; ++k) sat.update(Eigen::Vector2d(0.05, -0.05), 0.01, true);
  EXPECT_NEAR(sat.theta_c_x(), 0.1, 1e-12);
  EXPECT_NEAR(sat.theta_c_y(), -0.1, 1e-12);
}

// The body pose that keeps set B's feet where they stand on the ground after the joints
// change: the rigid transform that best maps the new body-frame feet onto the old world feet.
Vec2 projected_cog_after(const JointVector& q0, const JointVector& q1, const Mat3& R0) {
  Eigen::Matrix3d src, dst;
  for (int n = 0; n < 3; ++n) {
    const std::size_t i = robot().set_b[n];
    dst.col(n) = R0 * foot_position(robot().legs[i], leg_angles(q0, i));
    src.col(n) = foot_position(robot().legs[i], leg_angles(q1, i));
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, false);
  RobotFrames f;
  robot_forward(robot(), q1, f);
  const Vec3 cog_body = robot_cog(robot(), f, Mat3::Identity());
  return (T.topLeftCorner<3, 3>() * cog_body + T.topRightCorner<3, 1>()).head<2>();
}

TEST(Posture, EachCompensationMovesTheProjectedCogTowardsTheIdealCog) {
  JointVector q0{};
  ASSERT_EQ(standing_pose(robot(), q0), IkStatus::kOk);
  std::array<bool, kLegs> b{};
  for (std::size_t i : robot().set_b) b[i] = true;
  for (int axis = 0; axis < 2; ++axis) {
    for (double slope_deg : {-15.0, -5.0, 5.0, 15.0}) {
      // A slope about X (pitch, gamma) creates e_y; about Y (roll, beta) creates e_x.
      const double gamma = axis == 1 ? slope_deg * M_PI / 180 : 0.0;
      const double beta = axis == 0 ? slope_deg * M_PI / 180 : 0.0;
      const Mat3 R0 = rotation_Rp(gamma, beta, 0.0);
      RobotFrames f;
      Stability s;
      compute_stability(robot(), q0, gamma, beta, b, f, s);
      const double e0 = s.e[axis];
      ASSERT_GT(std::abs(e0), 1e-3) << "slope " << slope_deg;
      // The controller's response to e0 (delta-theta has the sign of e for positive gains).
      const double theta_c = std::copysign(0.02, e0);
      JointVector q1 = q0;
      for (const CompensationTarget& t : axis == 0 ? robot().comp_x : robot().comp_y) {
        q1[t.leg * 3 + 1] += t.sign * theta_c;
        q1[t.leg * 3 + 2] -= t.sign * theta_c;
      }
      const Vec2 cog_after = projected_cog_after(q0, q1, R0);
      const double e1 = s.ideal_cog[axis] - cog_after[axis];  // the feet (and the ideal COG) stay put
      EXPECT_LT(std::abs(e1), std::abs(e0)) << "axis " << axis << " slope " << slope_deg;
      EXPECT_EQ(std::signbit(e1), std::signbit(e0)) << "small step must not overshoot";
    }
  }
}

}  // namespace
}  // namespace hexapod

namespace hexapod {
namespace {

// The paper's reading of Eqs. 13-14: the output is the compensation angle itself (deg).
TEST(Posture, PositionalLawIsTheAngleItself) {
  PostureOptions o;
  o.law = PostureLaw::kPositional;
  o.rate_filter_tau = 1e-9;
  o.max_compensation = 1.0;
  PostureController c(ControllerMode::kLinearLarge, nullptr, o);
  EXPECT_EQ(c.law(), PostureLaw::kPositional);
  for (int k = 0; k < 100; ++k) c.update(Eigen::Vector2d(0.010, -0.004), 0.01, true);
  // Constant error: theta_c = K_p e = 0.2 deg/mm * 10 mm = 2 deg and 0.5 * -4 = -2 deg, at once and for ever.
  EXPECT_NEAR(c.theta_c_x(), 2.0 * M_PI / 180, 1e-9);
  EXPECT_NEAR(c.theta_c_y(), -2.0 * M_PI / 180, 1e-9);
  // A rising error adds K_d de: e_y from -4 to -3 mm in 10 ms is +100 mm/s.
  c.update(Eigen::Vector2d(0.010, -0.003), 0.01, true);
  EXPECT_NEAR(c.theta_c_y(), (0.5 * -3.0 + 0.05 * 100.0) * M_PI / 180, 1e-6);
  // Inactive: held. The error gone: the compensation gone (no integral).
  const double held = c.theta_c_y();
  c.update(Eigen::Vector2d(0.0, 0.0), 0.01, false);
  EXPECT_EQ(c.theta_c_y(), held);
  c.update(Eigen::Vector2d(0.0, 0.0), 0.01, true);
  c.update(Eigen::Vector2d(0.0, 0.0), 0.01, true);
  EXPECT_NEAR(c.theta_c_x(), 0.0, 1e-12);
  EXPECT_NEAR(c.theta_c_y(), 0.0, 1e-12);
}

// The other literal reading: delta_theta (deg) added to theta_c every tick, whatever dt: the
// integrating law with its gains times 1/dt.
TEST(Posture, IncrementalLawStepsTheAngleEachTick) {
  PostureOptions o;
  o.law = PostureLaw::kIncremental;
  o.rate_filter_tau = 1e-9;
  o.max_compensation = 1.0;
  PostureController inc(ControllerMode::kLinearSmall, nullptr, o);
  o.law = PostureLaw::kIntegrating;
  o.custom = {0.2 / 0.02, 0.3 / 0.02, 0.05 / 0.02, 0.05 / 0.02};
  PostureController integ(ControllerMode::kLinearCustom, nullptr, o);
  const Eigen::Vector2d e(0.002, -0.001);  // 2 mm, -1 mm: 0.4 and -0.3 deg a tick
  for (int k = 0; k < 5; ++k) {
    inc.update(e, 0.02, true);
    integ.update(e, 0.02, true);
  }
  EXPECT_NEAR(inc.theta_c_x(), 5 * 0.4 * M_PI / 180, 1e-9);
  EXPECT_NEAR(inc.theta_c_y(), 5 * -0.3 * M_PI / 180, 1e-9);
  EXPECT_NEAR(inc.theta_c_x(), integ.theta_c_x(), 1e-12);
  EXPECT_NEAR(inc.theta_c_y(), integ.theta_c_y(), 1e-12);
  // Bounded like the others.
  for (int k = 0; k < 1000; ++k) inc.update(e, 0.02, true);
  EXPECT_NEAR(inc.theta_c_x(), 1.0, 1e-12);
  PostureLaw law{};
  EXPECT_TRUE(parse_posture_law("incremental", law));
  EXPECT_EQ(law, PostureLaw::kIncremental);
  EXPECT_STREQ(to_string(PostureLaw::kIncremental), "incremental");
}

TEST(Posture, CustomGainsAndLawNamesParse) {
  PostureOptions o;
  o.custom = {1.0, 2.0, 0.0, 0.0};
  PostureController c(ControllerMode::kLinearCustom, nullptr, o);
  c.update(Eigen::Vector2d(0.001, 0.001), 0.01, true);
  EXPECT_DOUBLE_EQ(c.delta_theta().x(), 1.0);
  EXPECT_DOUBLE_EQ(c.delta_theta().y(), 2.0);
  PostureLaw law{};
  EXPECT_TRUE(parse_posture_law("positional", law));
  EXPECT_EQ(law, PostureLaw::kPositional);
  EXPECT_TRUE(parse_posture_law("integrating", law));
  EXPECT_EQ(law, PostureLaw::kIntegrating);
  EXPECT_FALSE(parse_posture_law("Positional", law));
  ControllerMode m{};
  EXPECT_TRUE(parse_controller("linear", m));
  EXPECT_EQ(m, ControllerMode::kLinearCustom);
}

// The robot description chooses the law; the control core follows it unless overridden.
TEST(Posture, RobotDescriptionChoosesTheLaw) {
  RobotModel m = robot();
  m.compensation.law = PostureLaw::kPositional;
  ControlCore a(m, ControllerMode::kFuzzy, nullptr);
  EXPECT_EQ(a.posture().law(), PostureLaw::kPositional);
  PostureOptions o;
  o.law_override = true;
  o.law = PostureLaw::kIntegrating;
  ControlCore b(m, ControllerMode::kFuzzy, nullptr, o);
  EXPECT_EQ(b.posture().law(), PostureLaw::kIntegrating);
}

}  // namespace
}  // namespace hexapod
