#include "hexapod/core/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod {

Iso3 dh_transform(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Iso3 T = Iso3::Identity();
  T.matrix() << ct, -st * ca, st * sa, a * ct,
                st, ct * ca, -ct * sa, a * st,
                0.0, sa, ca, d,
                0.0, 0.0, 0.0, 1.0;
  return T;
}

void leg_forward(const LegSpec& leg, const LegAngles& q, LegFrames& out) {
  const DhRow& r0 = leg.dh[0];
  out.frames[0] = dh_transform(r0.theta_offset, r0.d, r0.a, r0.alpha);
  for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
    const DhRow& r = leg.dh[j + 1];
    out.frames[j + 1] = out.frames[j] * dh_transform(r.theta_offset + q[j], r.d, r.a, r.alpha);
  }
}

Vec3 foot_position(const LegSpec& leg, const LegAngles& q) {
  LegFrames f;
  leg_forward(leg, q, f);
  return f.foot();
}

Vec3 paper_closed_form_foot(const std::array<double, 4>& th, const std::array<double, 4>& L) {
  const double c1 = std::cos(th[0]), s1 = std::sin(th[0]), c2 = std::cos(th[1]), s2 = std::sin(th[1]);
  const double c3 = std::cos(th[2]), s3 = std::sin(th[2]), c4 = std::cos(th[3]), s4 = std::sin(th[3]);
  const double L1 = L[0], L2 = L[1], L3 = L[2], L4 = L[3];
  // Eq. 4
  const double x = L4 * c4 * (c1 * c2 * c3 + s1 * s3) - L4 * s4 * (c1 * c2 * s3 - s1 * c3) +
                   (c1 * c2 * L3 * c3 + s1 * L3 * s3 + L2 * c1 * c2 + L1 * c1);
  // Eq. 5
  const double y = L4 * c4 * (s1 * c2 * c3 - c1 * s3) - L4 * s4 * (s1 * c2 * s3 + c1 * c3) +
                   (s1 * c2 * L3 * c3 - c1 * L3 * s3 + s1 * L2 * c2 + L1 * s1);
  // Eq. 6
  const double z = L4 * c4 * (s2 * c3) - L4 * s4 * (s2 * s3) + (s2 * L3 * c3 + L2 * s2);
  return {x, y, z};
}

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kUnreachable: return "target out of the leg's reach";
    case IkStatus::kOutsideLimits: return "target needs a joint outside its limits";
    case IkStatus::kNotFinite: return "target is not finite";
  }
  return "unknown";
}

// Closed form for the structure validate() enforces: alpha_1 = 0, |alpha_2| = 90 deg,
// alpha_3 = alpha_4 = 0, all d = 0. The knee stays above the hip-foot line.
IkStatus leg_inverse(const LegSpec& leg, const Vec3& p, LegAngles& q) {
  if (!p.allFinite()) return IkStatus::kNotFinite;
  const DhRow& r0 = leg.dh[0];
  const Vec3 p1 = dh_transform(r0.theta_offset, r0.d, r0.a, r0.alpha).inverse() * p;
  const double theta2 = std::atan2(p1.y(), p1.x());
  const double s = std::sin(leg.dh[1].alpha) > 0.0 ? 1.0 : -1.0;
  const double X = std::hypot(p1.x(), p1.y()) - leg.dh[1].a;
  const double Y = s * p1.z();
  const double a3 = leg.dh[2].a, a4 = leg.dh[3].a;
  const double c4 = (X * X + Y * Y - a3 * a3 - a4 * a4) / (2.0 * a3 * a4);
  if (c4 > 1.0 || c4 < -1.0) return IkStatus::kUnreachable;
  const double theta4 = -s * std::acos(c4);
  const double theta3 = std::atan2(Y, X) - std::atan2(a4 * std::sin(theta4), a3 + a4 * std::cos(theta4));
  const std::array<double, 3> theta{theta2, theta3, theta4};
  IkStatus status = IkStatus::kOk;
  for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
    q[j] = std::remainder(theta[j] - leg.dh[j + 1].theta_offset, 2.0 * M_PI);
    if (q[j] < leg.joints[j].lower || q[j] > leg.joints[j].upper) status = IkStatus::kOutsideLimits;
  }
  return status;
}

Vec3 neutral_foot(const RobotModel& model, std::size_t leg) {
  const double psi = model.legs[leg].dh[0].theta_offset;
  return {model.gait.stance_radius * std::cos(psi), model.gait.stance_radius * std::sin(psi), -model.gait.stance_height};
}

IkStatus standing_pose(const RobotModel& model, JointVector& q) {
  for (std::size_t i = 0; i < kLegs; ++i) {
    LegAngles a{};
    const IkStatus s = leg_inverse(model.legs[i], neutral_foot(model, i), a);
    if (s != IkStatus::kOk) return s;
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) q[i * kJointsPerLeg + j] = a[j];
  }
  return IkStatus::kOk;
}

bool roll_pitch_deg(double w, double x, double y, double z, double& roll, double& pitch) {
  const Eigen::Quaterniond q(w, x, y, z);
  if (!q.coeffs().allFinite() || q.norm() < 0.5) return false;
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  roll = std::atan2(R(2, 1), R(2, 2)) * 180.0 / M_PI;
  pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0)) * 180.0 / M_PI;
  return true;
}

}  // namespace hexapod
