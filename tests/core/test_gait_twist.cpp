// Walking in any direction (gait.hpp): a foot at stroke fraction u is at exp(u xi) p_n. Checked
// here: support feet do not slide on the ground for any twist, the paper's straight walk is the
// special case, the mean body velocity is the commanded one, a new twist takes effect only where
// it moves no foot, and a twist the legs cannot follow is refused.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hexapod/core/gait.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

GaitParams velocity(double vx, double vy, double yaw_rate, double period = 1.6) {
  GaitParams p{0.0, 0.03, period};
  p.by_velocity = true;
  p.twist = {vx, vy, yaw_rate};
  return p;
}

// The body's pose after fraction lambda of a stroke, applied to a point of the body frame.
Vec3 in_world(const Stroke& xi, double lambda, const Vec3& p_body) { return foot_on_stroke(xi, p_body, lambda); }

void walk_to(Gait& g, GaitPhase phase, FootTargets& feet) {
  for (int k = 0; k < 20000 && g.phase() != phase; ++k) g.update(0.001, 0.0, feet);
  ASSERT_EQ(g.phase(), phase);
}

// Through step 3 the body moves one stroke at a constant rate while set A supports: each of its
// feet, carried into the world by the body's motion, must stay where it was.
TEST(GaitTwist, SupportFeetDoNotSlideUnderAnyTwist) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-0.03, 0.03), w(-0.25, 0.25);
  int checked = 0;
  for (int n = 0; n < 40; ++n) {
    Gait g(robot());
    g.command(GaitCommandType::kStand, {}, false);
    const GaitParams p = velocity(v(rng), v(rng), w(rng));
    if (!g.command(GaitCommandType::kWalk, p, false).accepted) continue;  // out of the workspace: refused, fine
    const Stroke xi = stroke_of(p);
    FootTargets feet;
    walk_to(g, GaitPhase::kStep3, feet);
    const double T3 = 0.5 * p.period;
    std::array<Vec3, kLegs> start{};
    bool first = true;
    for (double t = 0.0; g.phase() == GaitPhase::kStep3; t += 0.001) {
      g.update(0.001, 0.0, feet);
      if (g.phase() != GaitPhase::kStep3) break;
      const double lambda = g.phase_time() / T3;
      for (std::size_t leg : robot().set_a) {
        const Vec3 world = in_world(xi, lambda, feet[leg]);
        if (first) start[leg] = world;
        EXPECT_LT((world - start[leg]).norm(), 1e-9) << robot().legs[leg].name << " slid at lambda " << lambda;
      }
      first = false;
    }
    ++checked;
  }
  EXPECT_GE(checked, 30);  // most random twists are inside the workspace
}

TEST(GaitTwist, ThePapersStraightWalkIsTheForwardTwist) {
  const GaitParams paper{0.04, 0.03, 1.6};
  const GaitParams twist = velocity(1.5 * 0.04 / 1.6, 0.0, 0.0);  // 1.5 strokes per period
  Gait a(robot()), b(robot());
  for (auto* g : {&a, &b}) g->command(GaitCommandType::kStand, {}, false);
  ASSERT_TRUE(a.command(GaitCommandType::kWalk, paper, false).accepted);
  ASSERT_TRUE(b.command(GaitCommandType::kWalk, twist, false).accepted);
  FootTargets fa, fb;
  for (int k = 0; k < 4000; ++k) {
    a.update(0.001, 0.0, fa);
    b.update(0.001, 0.0, fb);
    for (std::size_t leg = 0; leg < kLegs; ++leg) ASSERT_LT((fa[leg] - fb[leg]).norm(), 1e-12) << k;
  }
}

// The body moves 1.5 strokes per period (step 3: 1, step 4: 1/2), so the stroke is twist T / 1.5;
// in {0} (X right, Y forward) base_link's x forward is +Y and y left is -X.
TEST(GaitTwist, TheMeanBodyVelocityIsTheCommandedOne) {
  const GaitParams p = velocity(0.02, 0.01, 0.1, 2.0);
  const Stroke xi = stroke_of(p);
  EXPECT_NEAR(1.5 * xi.dy / p.period, 0.02, 1e-12);
  EXPECT_NEAR(1.5 * -xi.dx / p.period, 0.01, 1e-12);
  EXPECT_NEAR(1.5 * xi.dpsi / p.period, 0.1, 1e-12);
}

TEST(GaitTwist, TurningOnTheSpotKeepsEveryFootOnItsCircle) {
  const Stroke xi{0.0, 0.0, 0.2};
  for (std::size_t leg = 0; leg < kLegs; ++leg) {
    const Vec3 n = neutral_foot(robot(), leg);
    for (double u : {-0.5, 0.5}) {
      const Vec3 f = foot_on_stroke(xi, n, u);
      EXPECT_NEAR(f.head<2>().norm(), n.head<2>().norm(), 1e-12);
      const double turned = std::atan2(n.x() * f.y() - n.y() * f.x(), n.x() * f.x() + n.y() * f.y());  // n -> f
      EXPECT_NEAR(turned, u * 0.2, 1e-12);
    }
  }
}

// A walk renewed with another twist changes the stroke at the next step 2, where every foot is
// at u = 0: no foot jumps.
TEST(GaitTwist, ANewTwistWhileWalkingMovesNoFootAtOnce) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(0.03, 0.0, 0.0), false).accepted);
  FootTargets feet, before;
  walk_to(g, GaitPhase::kStep3, feet);
  for (int k = 0; k < 100; ++k) g.update(0.001, 0.0, feet);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(0.0, 0.02, 0.2), false).accepted);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    before = feet;
    g.update(0.001, 0.0, feet);
    for (std::size_t leg = 0; leg < kLegs; ++leg) worst = std::max(worst, (feet[leg] - before[leg]).norm());
  }
  EXPECT_LT(worst, 0.002);  // m per 1 ms step: continuous motion only
  EXPECT_DOUBLE_EQ(g.params().twist.yaw_rate, 0.2);
}

TEST(GaitTwist, ATwistTheLegsCannotFollowIsRefusedWithTheLeg) {
  Gait g(robot());
  g.command(GaitCommandType::kStand, {}, false);
  const CommandResult r = g.command(GaitCommandType::kWalk, velocity(0.0, 0.0, 3.0), false);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.refusal, Refusal::kWorkspace);
  EXPECT_NE(std::string(r.why()).find("workspace of leg"), std::string::npos) << r.why();
  const CommandResult nan = g.command(GaitCommandType::kWalk, velocity(std::nan(""), 0.0, 0.0), false);
  EXPECT_EQ(nan.refusal, Refusal::kNotFinite);
}

}  // namespace
}  // namespace hexapod
