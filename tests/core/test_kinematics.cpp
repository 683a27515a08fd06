#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "hexapod/core/kinematics.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

LegAngles random_angles(const LegSpec& leg, std::mt19937& rng) {
  LegAngles q{};
  for (std::size_t j = 0; j < kJointsPerLeg; ++j)
    q[j] = std::uniform_real_distribution<double>(leg.joints[j].lower, leg.joints[j].upper)(rng);
  return q;
}

TEST(Kinematics, GenericChainEqualsPaperClosedFormWithPaperTwists) {
  // The printed matrices 0T1 .. 3T4 have alpha = 90, 90, 0, 0 deg and d = 0 (Table 2).
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(0.01, 0.2);
  const std::array<double, 4> alpha{M_PI / 2, M_PI / 2, 0.0, 0.0};
  for (int n = 0; n < 1000; ++n) {
    std::array<double, 4> th{}, L{};
    Iso3 T = Iso3::Identity();
    for (std::size_t i = 0; i < 4; ++i) {
      th[i] = angle(rng);
      L[i] = length(rng);
      T = T * dh_transform(th[i], 0.0, L[i], alpha[i]);  // Eq. 2
    }
    const Vec3 p = T.translation(), expected = paper_closed_form_foot(th, L);  // Eqs. 3-6
    ASSERT_NEAR((p - expected).norm(), 0.0, 1e-12) << "sample " << n;
  }
}

TEST(Kinematics, PaperTwistsPutTheCoxaAxisHorizontalOursVertical) {
  // Why the default robot does not use the printed alpha_1 = 90 deg: z1 (the coxa axis) would
  // lie in the body plane. Ours keeps it along Z0.
  const Iso3 paper = dh_transform(0.3, 0.0, 0.05, M_PI / 2);
  EXPECT_NEAR(paper.linear().col(2).z(), 0.0, 1e-12);
  LegFrames f;
  leg_forward(robot().legs[0], {0.0, 0.0, 0.0}, f);
  EXPECT_NEAR(std::abs(f.frames[0].linear().col(2).z()), 1.0, 1e-12);
  EXPECT_NEAR(f.frames[1].linear().col(2).z(), 0.0, 1e-12);  // femur axis horizontal
}

TEST(Kinematics, ForwardMatchesOrocosKdl) {
  std::mt19937 rng(2);
  for (const LegSpec& leg : robot().legs) {
    KDL::Chain chain;
    const DhRow& m = leg.dh[0];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), KDL::Frame::DH(m.a, m.alpha, m.d, m.theta_offset)));
    for (std::size_t j = 1; j < 4; ++j) {
      const DhRow& r = leg.dh[j];
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(r.a, r.alpha, r.d, r.theta_offset)));
    }
    KDL::ChainFkSolverPos_recursive fk(chain);
    for (int n = 0; n < 200; ++n) {
      const LegAngles q = random_angles(leg, rng);
      KDL::JntArray jq(3);
      for (unsigned j = 0; j < 3; ++j) jq(j) = q[j];
      KDL::Frame out;
      ASSERT_GE(fk.JntToCart(jq, out), 0);
      const Vec3 ours = foot_position(leg, q);
      ASSERT_NEAR(ours.x(), out.p.x(), 1e-12);
      ASSERT_NEAR(ours.y(), out.p.y(), 1e-12);
      ASSERT_NEAR(ours.z(), out.p.z(), 1e-12);
    }
  }
}

TEST(Kinematics, InverseRoundTripsOverTheWorkspace) {
  // The workspace: every q within limits whose foot lies beyond the femur joint (radial
  // reach r > 0); closer in, the foot is behind the coxa axis and the coxa would turn round.
  std::mt19937 rng(3);
  for (const LegSpec& leg : robot().legs) {
    int tested = 0;
    for (int n = 0; n < 3000; ++n) {
      const LegAngles q = random_angles(leg, rng);
      const double r = leg.dh[2].a * std::cos(q[1]) + leg.dh[3].a * std::cos(q[1] + q[2]);
      if (r <= 1e-3) continue;
      ++tested;
      const Vec3 p = foot_position(leg, q);
      LegAngles q2{};
      ASSERT_EQ(leg_inverse(leg, p, q2), IkStatus::kOk) << leg.name << " sample " << n;
      ASSERT_NEAR((foot_position(leg, q2) - p).norm(), 0.0, 1e-9);
      for (std::size_t j = 0; j < 3; ++j) ASSERT_NEAR(q2[j], q[j], 1e-6);
    }
    EXPECT_GT(tested, 1000) << leg.name;
  }
}

TEST(Kinematics, InverseReportsInsteadOfClamping) {
  const LegSpec& fr2 = robot().legs[robot().leg_index("FR2")];
  LegAngles q{};
  EXPECT_EQ(leg_inverse(fr2, Vec3(0.5, 0.0, -0.1), q), IkStatus::kUnreachable);
  // Straight behind the coxa along -Y: coxa angle -90 deg, outside its +-45 deg.
  EXPECT_EQ(leg_inverse(fr2, Vec3(0.05, -0.12, -0.1), q), IkStatus::kOutsideLimits);
  EXPECT_LT(q[0], fr2.joints[0].lower);
  EXPECT_EQ(leg_inverse(fr2, Vec3(NAN, 0.0, 0.0), q), IkStatus::kNotFinite);
  EXPECT_EQ(leg_inverse(fr2, Vec3(INFINITY, 0.0, 0.0), q), IkStatus::kNotFinite);
}

TEST(Kinematics, StandingPosePutsFeetAtStanceRadiusAndHeight) {
  JointVector q{};
  ASSERT_EQ(standing_pose(robot(), q), IkStatus::kOk);
  for (std::size_t i = 0; i < kLegs; ++i) {
    const Vec3 p = foot_position(robot().legs[i], leg_angles(q, i));
    EXPECT_NEAR(p.head<2>().norm(), robot().gait.stance_radius, 1e-9);
    EXPECT_NEAR(p.z(), -robot().gait.stance_height, 1e-9);
    EXPECT_NEAR(q[i * 3], 0.0, 1e-9);  // coxa straight out
  }
}

}  // namespace
}  // namespace hexapod
