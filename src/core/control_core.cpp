#include "hexapod/core/control_core.hpp"

#include <algorithm>

namespace hexapod {
namespace {
constexpr double kUnknownError = 1e9;  // m: never within the guard's epsilon
}  // namespace

void compute_stability(const RobotModel& model, const JointVector& q, double gamma, double beta,
                       const std::array<bool, kLegs>& supporting, RobotFrames& frames, Stability& out) {
  robot_forward(model, q, frames);
  const Mat3 R_p = rotation_Rp(gamma, beta, 0.0);
  std::array<Vec2, kLegs> feet_G;
  for (std::size_t i = 0; i < kLegs; ++i) feet_G[i] = (R_p * frames.legs[i].foot()).head<2>();  // Eq. 8
  out.cog = robot_cog(model, frames, R_p);
  out.cog_projection = out.cog.head<2>();
  support_polygon(feet_G, supporting, out.polygon);
  out.ideal_cog = polygon_centroid(out.polygon);
  out.margin = stability_margin(out.polygon, out.cog_projection);
  out.e = out.ideal_cog - out.cog_projection;
  out.statically_stable = out.margin > 0.0;
}

ControlCore::ControlCore(const RobotModel& model, ControllerMode mode, const GainSchedule* fuzzy, PostureOptions options)
    : model_(model), gait_(model), posture_(mode, fuzzy, options) {
  posture_.set_max_compensation(model.compensation.max_angle);
  if (!options.law_override) posture_.set_law(model.compensation.law);
  standing_pose(model, q_last_);
  for (std::size_t i = 0; i < kLegs; ++i) feet_[i] = neutral_foot(model, i);
}

CommandResult ControlCore::command(GaitCommandType type, const GaitParams& params) {
  const CommandResult r = gait_.command(type, params, guard_always_ || posture_.mode() != ControllerMode::kNone);
  if (r.accepted && type == GaitCommandType::kRelax) posture_.reset();
  return r;
}

void ControlCore::set_controller(ControllerMode mode) { posture_.set_mode(mode); }

// IK of every foot target moved by -shift. Returns the number of legs not kOk; a leg that cannot
// be solved at all (unreachable, not finite) keeps its last goal and is counted in *failed.
int ControlCore::solve_legs(const Vec3& shift, JointVector& q_goal, int* failed) const {
  int not_ok = 0;
  for (std::size_t i = 0; i < kLegs; ++i) {
    LegAngles a{};
    const IkStatus st = leg_inverse(model_.legs[i], feet_[i] - shift, a);
    not_ok += st != IkStatus::kOk ? 1 : 0;
    if (st == IkStatus::kNotFinite || st == IkStatus::kUnreachable) {
      a = leg_angles(q_last_, i);
      if (failed != nullptr) ++*failed;
    }
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) q_goal[i * kJointsPerLeg + j] = a[j];
  }
  return not_ok;
}

// theta_c added to theta_3 (femur), subtracted from theta_4 (tibia): the tibia keeps its
// attitude while the leg shortens or lengthens.
void ControlCore::apply_leg_angles(JointVector& q_goal) const {
  for (const auto* comp : {&model_.comp_x, &model_.comp_y}) {
    const double c = comp == &model_.comp_x ? posture_.theta_c_x() : posture_.theta_c_y();
    for (const CompensationTarget& t : *comp) {
      q_goal[t.leg * kJointsPerLeg + 1] += t.sign * c;
      q_goal[t.leg * kJointsPerLeg + 2] -= t.sign * c;
    }
  }
}

// The body moves by b over its feet: every foot target moves by -b. When some leg cannot reach,
// the largest reachable fraction of b is found by bisection and theta_c is scaled back to it.
void ControlCore::solve_body_shift(JointVector& q_goal) {
  const double k = model_.compensation.shift_per_rad;
  const Vec3 b(k * posture_.theta_c_x(), k * posture_.theta_c_y(), 0.0);
  int failed = 0;
  if (solve_legs(b, q_goal, &failed) == 0 || b.squaredNorm() == 0.0) {
    ik_failures_ += static_cast<std::uint64_t>(failed);
    return;
  }
  double lo = 0.0, hi = 1.0;
  for (int n = 0; n < 8; ++n) {
    const double mid = 0.5 * (lo + hi);
    (solve_legs(mid * b, q_goal, nullptr) == 0 ? lo : hi) = mid;
  }
  posture_.limit(lo);
  ++shift_limited_;
  failed = 0;
  solve_legs(lo * b, q_goal, &failed);
  ik_failures_ += static_cast<std::uint64_t>(failed);
}

void ControlCore::tick(const JointVector& q_measured, double gamma, double beta, double dt,
                       JointVector& q_goal, Stability& out, bool attitude_known) {
  out.supporting = gait_.supporting_legs();
  compute_stability(model_, q_measured, gamma, beta, out.supporting, frames_, out);
  // Until the IMU has spoken the attitude is unknown, not level: nothing leaves the stance.
  if (!attitude_known) dt = 0.0;
  // The guard compares with the polygon the robot is about to stand on: set B's.
  const bool active = gait_.controller_active();
  Vec2 e = out.e;
  if (gait_.waiting_for_cog()) {
    std::array<bool, kLegs> b{};
    for (std::size_t i : model_.set_b) b[i] = true;
    Stability b_only;
    compute_stability(model_, q_measured, gamma, beta, b, frames_, b_only);
    e = b_only.e;
  } else if (out.support == SupportSet::kByLeg && model_.gait.periodic_target == PeriodicTarget::kStance) {
    std::array<bool, kLegs> all{};
    all.fill(true);
    Stability stance;
    compute_stability(model_, q_measured, gamma, beta, all, frames_, stance);
    e = stance.e;
    out.ideal_cog = stance.ideal_cog;
  }
  // e's polygon: set B's while the guard waits (so the tripod's e is continuous through step 2),
  // else the supporting legs'. When it changes (ripple, wave), e jumps without any motion.
  std::array<bool, kLegs> e_polygon = out.supporting;
  if (out.support == SupportSet::kByLeg && model_.gait.periodic_target == PeriodicTarget::kStance) e_polygon.fill(true);
  if (gait_.waiting_for_cog()) {
    e_polygon.fill(false);
    for (std::size_t i : model_.set_b) e_polygon[i] = true;
  }
  if (e_polygon != e_polygon_) posture_.restart_derivative();
  e_polygon_ = e_polygon;
  posture_.update(e, dt, active && attitude_known);
  gait_.update(dt, attitude_known ? e.norm() : kUnknownError, feet_);

  if (model_.compensation.mode == CompensationMode::kBodyShift) {
    solve_body_shift(q_goal);
  } else {
    int failed = 0;
    solve_legs(Vec3::Zero(), q_goal, &failed);
    ik_failures_ += static_cast<std::uint64_t>(failed);
    apply_leg_angles(q_goal);
  }
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& js = model_.joint(k);
    q_goal[k] = std::clamp(q_goal[k], js.lower, js.upper);
  }
  q_last_ = q_goal;

  out.e = e;
  out.e_dot = posture_.e_dot();
  out.delta_theta = posture_.delta_theta();
  out.theta_c = Vec2(posture_.theta_c_x(), posture_.theta_c_y());
  out.phase = gait_.phase();
  out.support = gait_.support();
  out.controller = posture_.mode();
}

}  // namespace hexapod
