#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "hexapod/core/control_core.hpp"
#include "hexapod/core/stability.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;

SupportPolygon hull(std::initializer_list<Vec2> pts) {
  std::array<Vec2, kLegs> p{};
  std::array<bool, kLegs> mask{};
  std::size_t i = 0;
  for (const Vec2& v : pts) {
    p[i] = v;
    mask[i++] = true;
  }
  SupportPolygon poly;
  support_polygon(p, mask, poly);
  return poly;
}

TEST(Stability, RotationMatchesEquation7) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> a(-M_PI, M_PI);
  for (int n = 0; n < 100; ++n) {
    const double g = a(rng), b = a(rng), f = a(rng);
    Mat3 eq7;  // printed element by element
    eq7 << std::cos(f) * std::cos(b), std::cos(f) * std::sin(b) * std::sin(g) - std::sin(f) * std::cos(g), std::cos(f) * std::sin(b) * std::cos(g) + std::sin(f) * std::sin(g),
           std::sin(f) * std::cos(b), std::sin(f) * std::sin(b) * std::sin(g) + std::cos(f) * std::cos(g), std::sin(f) * std::sin(b) * std::cos(g) - std::cos(f) * std::sin(g),
           -std::sin(b), std::cos(b) * std::sin(g), std::cos(b) * std::cos(g);
    ASSERT_NEAR((rotation_Rp(g, b, f) - eq7).norm(), 0.0, 1e-12);
  }
}

TEST(Stability, TriangleByHand) {
  const SupportPolygon t = hull({{0, 0}, {1, 0}, {0, 1}});
  ASSERT_EQ(t.n, 3u);
  EXPECT_NEAR(stability_margin(t, {0.25, 0.25}), 0.25, 1e-12);
  EXPECT_NEAR(stability_margin(t, {0.1, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(stability_margin(t, {0.45, 0.45}), (1.0 - 0.9) / std::sqrt(2.0), 1e-12);  // hypotenuse
  const Vec2 c = polygon_centroid(t);
  EXPECT_NEAR(c.x(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(c.y(), 1.0 / 3, 1e-12);
  EXPECT_NEAR(stability_margin(t, {0.5, 0.0}), 0.0, 1e-12);   // on an edge
  EXPECT_NEAR(stability_margin(t, {2.0, 0.0}), -1.0, 1e-12);  // outside, nearest a vertex
  EXPECT_NEAR(stability_margin(t, {0.5, -0.2}), -0.2, 1e-12); // outside, nearest an edge
}

TEST(Stability, HexagonAndInteriorPoints) {
  // Regular hexagon of circumradius 1 given out of order, plus an interior point to drop.
  std::array<Vec2, kLegs> p{};
  const int order[kLegs] = {3, 0, 5, 1, 4, 2};
  for (int i = 0; i < 6; ++i) p[i] = {std::cos(order[i] * M_PI / 3), std::sin(order[i] * M_PI / 3)};
  std::array<bool, kLegs> all{};
  all.fill(true);
  SupportPolygon h;
  support_polygon(p, all, h);
  ASSERT_EQ(h.n, 6u);
  for (std::size_t i = 0; i < h.n; ++i) {  // counter-clockwise
    const Vec2 a = h.vertex[i], b = h.vertex[(i + 1) % h.n], c = h.vertex[(i + 2) % h.n];
    EXPECT_GT((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0.0);
  }
  EXPECT_NEAR(stability_margin(h, {0, 0}), std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(polygon_centroid(h).norm(), 0.0, 1e-12);
  const SupportPolygon with_inner = hull({{1, 0}, {-0.5, 0.866}, {0.1, 0.1}, {-0.5, -0.866}});
  EXPECT_EQ(with_inner.n, 3u);
}

TEST(Stability, DegeneratePolygons) {
  const SupportPolygon line = hull({{0, 0}, {1, 0}, {2, 0}});
  EXPECT_EQ(line.n, 2u);  // collinear middle point dropped
  EXPECT_NEAR(stability_margin(line, {1.0, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(stability_margin(line, {1.0, 0.0}), 0.0, 1e-12);
  const SupportPolygon point = hull({{1, 1}, {1, 1}});
  EXPECT_EQ(point.n, 1u);
  EXPECT_NEAR(stability_margin(point, {1, 2}), -1.0, 1e-12);
  const SupportPolygon empty = hull({});
  EXPECT_EQ(stability_margin(empty, {0, 0}), -std::numeric_limits<double>::infinity());
}

TEST(Stability, StandingRobotIsCentredAndCogFollowsEquation12) {
  JointVector q{};
  ASSERT_EQ(standing_pose(robot(), q), IkStatus::kOk);
  RobotFrames f;
  robot_forward(robot(), q, f);
  const Vec3 cog = robot_cog(robot(), f, Mat3::Identity());
  EXPECT_NEAR(cog.x(), 0.0, 1e-12);  // symmetric stance
  EXPECT_NEAR(cog.y(), 0.0, 1e-12);
  EXPECT_LT(cog.z(), 0.0);  // legs hang below the chest
  // Eq. 12 by hand for the z component: mass-weighted link COGs, body at the origin.
  double mz = 0.0;
  for (std::size_t i = 0; i < kLegs; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      mz += robot().legs[i].joints[j].mass * (f.legs[i].frames[j + 1] * Vec3(-robot().legs[i].joints[j].bias, 0, 0)).z();
  EXPECT_NEAR(cog.z(), mz / robot().total_mass(), 1e-12);
  const Mat3 R = rotation_Rp(0.2, -0.1, 0.0);
  EXPECT_NEAR((robot_cog(robot(), f, R) - R * cog).norm(), 0.0, 1e-12);
}

TEST(Stability, MarginShrinksUphillAndTurnsNegative) {
  // Body pitched nose-up by the slope (rotation about X): the projected COG moves back
  // towards the rear edge of the tripod (the paper's robot tipped over backwards).
  JointVector q{};
  ASSERT_EQ(standing_pose(robot(), q), IkStatus::kOk);
  std::array<bool, kLegs> b{};
  for (std::size_t i : robot().set_b) b[i] = true;
  RobotFrames f;
  double previous = std::numeric_limits<double>::infinity();
  bool went_negative = false;
  for (int deg = 0; deg <= 60; deg += 2) {
    Stability s;
    compute_stability(robot(), q, deg * M_PI / 180, 0.0, b, f, s);
    EXPECT_LT(s.margin, previous) << deg;
    EXPECT_GE(s.e.y(), -1e-12) << deg;  // ideal COG ahead of the projection
    previous = s.margin;
    went_negative = went_negative || s.margin < 0.0;
    EXPECT_EQ(s.statically_stable, s.margin > 0.0);
  }
  EXPECT_TRUE(went_negative);
}

}  // namespace
}  // namespace hexapod
