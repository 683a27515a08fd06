// Ripple and wave (periodic_gait.hpp) through the Gait front: the leg sequence of each gait,
// support feet that do not slide under any twist (the body's motion is measured from the feet
// themselves), swing feet inside the workspace, the mean velocity against the command, no foot
// target jumping between ticks through stepping in, a stroke change and stepping out, and gait
// changes only through the stance.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hexapod/core/gait.hpp"
#include "robot.hpp"

namespace hexapod {
namespace {

using hexapod::test::robot;
constexpr double kDt = 0.002;  // s

GaitParams velocity(GaitKind g, double vx, double vy, double yaw_rate, double period = 1.6) {
  GaitParams p{0.0, 0.03, period};
  p.by_velocity = true;
  p.twist = {vx, vy, yaw_rate};
  p.gait = g;
  return p;
}

int in_air(const Gait& g) {
  int n = 0;
  for (bool s : g.supporting_legs()) n += s ? 0 : 1;
  return n;
}

// A planar rigid motion (x, y, psi) of the body frame.
struct Pose2 {
  double x = 0.0, y = 0.0, psi = 0.0;
};

// The body's motion over one tick, from two feet that support in both ticks: the ground does
// not move, so the feet move by the inverse of the body's motion in its frame.
bool body_step(const FootTargets& a, const FootTargets& b, const std::array<bool, kLegs>& sa,
               const std::array<bool, kLegs>& sb, Pose2& d, double* residual) {
  std::size_t i = kLegs, j = kLegs;
  for (std::size_t k = 0; k < kLegs; ++k) {
    if (!(sa[k] && sb[k])) continue;
    if (i == kLegs) i = k;
    else if (j == kLegs) j = k;
  }
  if (j == kLegs) return false;
  const double a0 = std::atan2(a[j].y() - a[i].y(), a[j].x() - a[i].x());
  const double b0 = std::atan2(b[j].y() - b[i].y(), b[j].x() - b[i].x());
  const double dpsi = -(b0 - a0);  // feet turn by -dpsi in the body
  // foot_a = R(dpsi) foot_b + t  (the body moved by (t, dpsi)).
  const double c = std::cos(dpsi), s = std::sin(dpsi);
  d = {a[i].x() - (c * b[i].x() - s * b[i].y()), a[i].y() - (s * b[i].x() + c * b[i].y()), dpsi};
  double worst = 0.0;
  for (std::size_t k = 0; k < kLegs; ++k) {
    if (!(sa[k] && sb[k])) continue;
    const double ex = c * b[k].x() - s * b[k].y() + d.x - a[k].x(), ey = s * b[k].x() + c * b[k].y() + d.y - a[k].y();
    worst = std::max(worst, std::hypot(ex, ey) + std::abs(b[k].z() - a[k].z()));
  }
  *residual = worst;
  return true;
}

void compose(Pose2& w, const Pose2& d) {
  const double c = std::cos(w.psi), s = std::sin(w.psi);
  w = {w.x + c * d.x - s * d.y, w.y + s * d.x + c * d.y, w.psi + d.psi};
}

double max_jump(const FootTargets& a, const FootTargets& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < kLegs; ++k) m = std::max(m, (a[k] - b[k]).norm());
  return m;
}

void run_until(Gait& g, GaitPhase phase, FootTargets& feet, double limit_s = 20.0) {
  for (double t = 0.0; t < limit_s && g.phase() != phase; t += kDt) g.update(kDt, 0.0, feet);
  ASSERT_EQ(g.phase(), phase) << to_string(g.phase());
}

TEST(GaitPeriodic, WaveLiftsOneLegAtATimeRearToFrontLeftThenRight) {
  Gait g(robot());
  FootTargets feet{};
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kWave, 0.02, 0.0, 0.0), false).accepted);
  run_until(g, GaitPhase::kWalk, feet);
  std::string order;
  std::array<bool, kLegs> last = g.supporting_legs();
  for (int k = 0; k < static_cast<int>(2 * 1.6 / kDt) - 5; ++k) {
    g.update(kDt, 0.0, feet);
    ASSERT_LE(in_air(g), 1);
    const auto now = g.supporting_legs();
    for (std::size_t i = 0; i < kLegs; ++i)
      if (last[i] && !now[i]) order += robot().legs[i].name + " ";
    last = now;
  }
  // Two cycles from a cycle start; the first lift-off is the left rear leg's (phase 0, plus half
  // the hand-over).
  EXPECT_EQ(order, "FL3 FL2 FL1 FR3 FR2 FR1 FL3 FL2 FL1 FR3 FR2 FR1 ") << order;
}

TEST(GaitPeriodic, RippleKeepsFourFeetDownAndNeverLiftsNeighbours) {
  Gait g(robot());
  FootTargets feet{};
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kRipple, 0.02, 0.0, 0.0), false).accepted);
  run_until(g, GaitPhase::kWalk, feet);
  const RobotModel& m = robot();
  std::array<int, kLegs> lifts{};
  std::array<bool, kLegs> last = g.supporting_legs();
  for (int k = 0; k < static_cast<int>(3 * 1.6 / kDt) - 5; ++k) {
    g.update(kDt, 0.0, feet);
    const auto s = g.supporting_legs();
    ASSERT_LE(in_air(g), 2);
    for (std::size_t i = 0; i < kLegs; ++i) {
      if (last[i] && !s[i]) ++lifts[i];
      for (std::size_t j = i + 1; j < kLegs; ++j) {
        if (s[i] || s[j]) continue;
        const std::string a = m.legs[i].name, b = m.legs[j].name;
        EXPECT_NE(a[1], b[1]) << a << " and " << b << " in the air together: same side";
        EXPECT_NE(a[2], b[2]) << a << " and " << b << " in the air together: same position";
      }
    }
    last = s;
  }
  for (std::size_t i = 0; i < kLegs; ++i) EXPECT_EQ(lifts[i], 3) << m.legs[i].name;
  EXPECT_EQ(g.support(), SupportSet::kByLeg);
  EXPECT_TRUE(g.controller_active());
}

// Random twists in both gaits: measured from the feet, the body moves rigidly (support feet
// stay on the ground to 1e-9 m), every foot stays reachable, and the mean velocity over whole
// cycles is the command.
TEST(GaitPeriodic, SupportFeetDoNotSlideAndTheBodyFollowsTheTwist) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> v(-0.03, 0.03), w(-0.25, 0.25);
  int runs = 0;
  for (GaitKind kind : {GaitKind::kRipple, GaitKind::kWave}) {
    for (int n = 0; n < 12; ++n) {
      const GaitParams p = velocity(kind, v(rng), v(rng), w(rng));
      Gait g(robot());
      FootTargets feet{}, prev{};
      ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
      const CommandResult r = g.command(GaitCommandType::kWalk, p, false);
      if (!r.accepted) continue;  // beyond some leg's reach: refused, see below
      ++runs;
      run_until(g, GaitPhase::kWalk, feet);
      Pose2 body;
      double worst = 0.0;
      const int ticks = static_cast<int>(std::lround(3 * 1.6 / kDt));
      auto sprev = g.supporting_legs();
      prev = feet;
      for (int k = 0; k < ticks; ++k) {
        g.update(kDt, 0.0, feet);
        const auto s = g.supporting_legs();
        Pose2 d;
        double res = 0.0;
        ASSERT_TRUE(body_step(prev, feet, sprev, s, d, &res));
        worst = std::max(worst, res);
        compose(body, d);
        for (std::size_t i = 0; i < kLegs; ++i) {
          LegAngles q{};
          ASSERT_EQ(leg_inverse(robot().legs[i], feet[i], q), IkStatus::kOk) << robot().legs[i].name;
        }
        prev = feet;
        sprev = s;
      }
      EXPECT_LT(worst, 1e-9) << to_string(kind);
      EXPECT_NEAR(g.cycles(), 3.0, 1.0);  // the clock's rounding decides the last tick
      // Over 3 periods the body turned and moved 3 T times the twist ({0}: x right, y forward).
      const double T = 3 * 1.6;
      EXPECT_NEAR(body.psi, p.twist.yaw_rate * T, 1e-6) << to_string(kind);
      // The chord of an arc: the pose reached by the constant twist for T.
      const Vec3 end = foot_on_stroke({-p.twist.vy * T, p.twist.vx * T, p.twist.yaw_rate * T}, Vec3::Zero(), 1.0);
      EXPECT_NEAR(body.x, end.x(), 1e-6) << to_string(kind);
      EXPECT_NEAR(body.y, end.y(), 1e-6) << to_string(kind);
    }
  }
  EXPECT_GE(runs, 16);
}

// Stepping in, a new twist mid-walk (to the opposite direction), stepping out, ticking every dt:
// the largest move of a foot target in one tick. Returns the time the walk took to stand again.
double start_change_stop(GaitKind kind, double dt, double& worst) {
  Gait g(robot());
  FootTargets feet{}, prev{};
  g.command(GaitCommandType::kStand, {}, false);
  g.update(dt, 0.0, feet);
  const FootTargets stance = feet;
  EXPECT_TRUE(g.command(GaitCommandType::kWalk, velocity(kind, 0.02, 0.0, 0.1), false).accepted);
  EXPECT_EQ(g.phase(), GaitPhase::kStepIn);
  prev = feet;
  worst = 0.0;
  double t = 0.0;
  bool changed = false, stopped = false;
  for (; t < 20.0 && !(stopped && g.phase() == GaitPhase::kStand); t += dt) {
    g.update(dt, 0.0, feet);
    worst = std::max(worst, max_jump(prev, feet));
    prev = feet;
    if (!changed && t > 2.5) {
      changed = g.command(GaitCommandType::kWalk, velocity(kind, -0.02, 0.01, -0.1), false).accepted;
      EXPECT_TRUE(changed);
    }
    if (!stopped && t > 6.1) stopped = g.command(GaitCommandType::kStop, {}, false).accepted;
  }
  EXPECT_EQ(g.phase(), GaitPhase::kStand) << to_string(kind);
  EXPECT_LT(max_jump(stance, feet), 1e-12) << to_string(kind);
  return t;
}

// No foot target jumps: halving the tick halves the largest move in a tick (a jump would stay the
// same size), and that move is within the swing's own speed (under 1.25 m/s). The walk ends in
// the stance, at most two periods after the stop.
TEST(GaitPeriodic, NoFootJumpsThroughStartChangeAndStop) {
  for (GaitKind kind : {GaitKind::kRipple, GaitKind::kWave}) {
    double coarse = 0.0, fine = 0.0;
    const double t = start_change_stop(kind, kDt, coarse);
    start_change_stop(kind, kDt / 2, fine);
    EXPECT_LT(coarse, 2.5e-3) << to_string(kind);
    EXPECT_LT(fine / coarse, 0.6) << to_string(kind) << ": " << fine << " m against " << coarse << " m";
    // The stop is taken at a cycle start (at most a period) and stepping out takes one period.
    EXPECT_LT(t, 6.1 + 2 * 1.6 + 0.01) << to_string(kind);
  }
}

TEST(GaitPeriodic, StepInTakesOnePeriodWithTheGaitsFeetDown) {
  for (GaitKind kind : {GaitKind::kRipple, GaitKind::kWave}) {
    Gait g(robot());
    FootTargets feet{};
    ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
    ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(kind, 0.02, 0.0, 0.0), false).accepted);
    double t = 0.0;
    for (; g.phase() == GaitPhase::kStepIn && t < 5.0; t += kDt) {
      g.update(kDt, 0.0, feet);
      ASSERT_LE(in_air(g), kind == GaitKind::kWave ? 1 : 2) << to_string(kind) << " t " << t;
    }
    EXPECT_NEAR(t, 1.6, 2 * kDt) << to_string(kind);
    EXPECT_EQ(g.phase(), GaitPhase::kWalk);
  }
}

TEST(GaitPeriodic, AnotherGaitStartsOnlyFromTheStance) {
  Gait g(robot());
  FootTargets feet{};
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kTripod, 0.02, 0.0, 0.0), false).accepted);
  run_until(g, GaitPhase::kStep3, feet);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kWave, 0.01, 0.0, 0.0), false).accepted);
  EXPECT_EQ(g.kind(), GaitKind::kTripod);  // still the tripod until it has stopped
  bool stood = false;
  for (double t = 0.0; t < 5.0 && g.phase() != GaitPhase::kStepIn; t += kDt) {
    g.update(kDt, 0.0, feet);
    if (g.phase() == GaitPhase::kStep4) { ASSERT_EQ(g.kind(), GaitKind::kTripod); }
    stood = stood || g.phase() == GaitPhase::kStand;
  }
  EXPECT_EQ(g.phase(), GaitPhase::kStepIn);
  EXPECT_EQ(g.kind(), GaitKind::kWave);
  // Back to the tripod: the wave steps out first, then step 2.
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kTripod, 0.02, 0.0, 0.0), false).accepted);
  run_until(g, GaitPhase::kStepOut, feet);
  run_until(g, GaitPhase::kStep2, feet);
  EXPECT_EQ(g.kind(), GaitKind::kTripod);
  // Stand is refused in every gait's motion.
  EXPECT_EQ(g.command(GaitCommandType::kStand, {}, false).refusal, Refusal::kWhileWalking);
}

// A walk after a stop: before the stop is taken it cancels it; while stepping out, the gait
// walks again once it has stood (a renewed teleop lease, say).
TEST(GaitPeriodic, AWalkAfterAStopWalksOn) {
  Gait g(robot());
  FootTargets feet{};
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  const GaitParams walk = velocity(GaitKind::kWave, 0.02, 0.0, 0.0);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, walk, false).accepted);
  run_until(g, GaitPhase::kWalk, feet);
  ASSERT_TRUE(g.command(GaitCommandType::kStop, {}, false).accepted);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, walk, false).accepted);
  for (int k = 0; k < static_cast<int>(2 * 1.6 / kDt); ++k) {
    g.update(kDt, 0.0, feet);
    ASSERT_EQ(g.phase(), GaitPhase::kWalk);
  }
  ASSERT_TRUE(g.command(GaitCommandType::kStop, {}, false).accepted);
  run_until(g, GaitPhase::kStepOut, feet);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, walk, false).accepted);
  double t = 0.0;
  for (; g.phase() == GaitPhase::kStepOut && t < 5.0; t += kDt) g.update(kDt, 0.0, feet);
  EXPECT_EQ(g.phase(), GaitPhase::kStepIn);  // the stance reached, the walk starts on the same tick
  EXPECT_GT(t, 1.0);                         // after stepping out (one period, 1.6 s, begun before)
}

TEST(GaitPeriodic, BadGaitsAndUnreachableTwistsAreRefused) {
  Gait g(robot());
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  GaitParams p = velocity(GaitKind::kRipple, 0.02, 0.0, 0.0);
  p.gait = static_cast<GaitKind>(7);
  CommandResult r = g.command(GaitCommandType::kWalk, p, false);
  EXPECT_EQ(r.refusal, Refusal::kUnknownGait);
  EXPECT_NE(std::string(r.why()).find("unknown gait 7"), std::string::npos) << r.why();
  r = g.command(GaitCommandType::kWalk, velocity(GaitKind::kWave, 0.5, 0.0, 0.0), false);
  EXPECT_EQ(r.refusal, Refusal::kWorkspace) << r.why();
  EXPECT_EQ(g.phase(), GaitPhase::kStand);
}

TEST(GaitPeriodic, AFaultPutsTheFeetDownWhereTheyAre) {
  Gait g(robot());
  FootTargets feet{}, before{};
  ASSERT_TRUE(g.command(GaitCommandType::kStand, {}, false).accepted);
  ASSERT_TRUE(g.command(GaitCommandType::kWalk, velocity(GaitKind::kRipple, 0.02, 0.0, 0.0), false).accepted);
  run_until(g, GaitPhase::kWalk, feet);
  for (int k = 0; k < 100; ++k) g.update(kDt, 0.0, feet);
  before = feet;
  g.fault("test");
  g.update(kDt, 0.0, feet);
  EXPECT_EQ(g.phase(), GaitPhase::kHold);
  for (std::size_t i = 0; i < kLegs; ++i) {
    EXPECT_NEAR(feet[i].x(), before[i].x(), 1e-12);
    EXPECT_NEAR(feet[i].y(), before[i].y(), 1e-12);
    EXPECT_NEAR(feet[i].z(), neutral_foot(robot(), i).z(), 1e-12);  // on the ground
  }
  const FootTargets held = feet;
  for (int k = 0; k < 100; ++k) g.update(kDt, 0.0, feet);
  EXPECT_LT(max_jump(held, feet), 1e-12);
}

}  // namespace
}  // namespace hexapod
