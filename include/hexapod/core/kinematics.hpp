// Leg kinematics of Section 3.2: the D-H transform (Eq. 1), its chain (Eqs. 2-3), and the
// analytic inverse for the coxa-femur-tibia leg. Frame {0} is the chest centre, Y0 forward.
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Geometry>

#include "hexapod/core/model.hpp"

namespace hexapod {

using Vec3 = Eigen::Vector3d;
using Iso3 = Eigen::Isometry3d;
using LegAngles = std::array<double, kJointsPerLeg>;  // q of coxa, femur, tibia (rad)
using JointVector = std::array<double, kJoints>;      // q of all joints, robot order

// Eq. 1: {i-1} -> {i} for joint angle theta (already including the row's offset).
Iso3 dh_transform(double theta, double d, double a, double alpha);

// Frames {1}..{4} of one leg in {0} (index 0 is {1}); Eq. 2 gives frames[3] = 0T4.
struct LegFrames {
  std::array<Iso3, 4> frames;
  const Vec3 foot() const { return frames[3].translation(); }  // Eq. 3
};

void leg_forward(const LegSpec& leg, const LegAngles& q, LegFrames& out);
Vec3 foot_position(const LegSpec& leg, const LegAngles& q);

// Paper's printed closed form, Eqs. 4-6, for the paper's twists (alpha = 90, 90, 0, 0 deg);
// theta = (theta_1 .. theta_4), L = (L_1 .. L_4). Used to check our generic chain.
Vec3 paper_closed_form_foot(const std::array<double, 4>& theta, const std::array<double, 4>& L);

enum class IkStatus { kOk, kUnreachable, kOutsideLimits, kNotFinite };
const char* to_string(IkStatus s);

// Analytic inverse kinematics of one leg: foot target p in {0} -> q. Knee-up solution (tibia
// below the femur). Never clamps: a target out of reach or out of limits is reported.
IkStatus leg_inverse(const LegSpec& leg, const Vec3& p, LegAngles& q);

// The standing pose of the robot description (feet at stance radius and height).
Vec3 neutral_foot(const RobotModel& model, std::size_t leg);
IkStatus standing_pose(const RobotModel& model, JointVector& q);

inline LegAngles leg_angles(const JointVector& q, std::size_t leg) {
  return {q[leg * kJointsPerLeg], q[leg * kJointsPerLeg + 1], q[leg * kJointsPerLeg + 2]};
}

// Roll (about X, the paper's gamma) and pitch (about Y, beta) of an orientation quaternion w, x,
// y, z, in degrees. False, and nothing written, for a quaternion not finite or far from unit.
bool roll_pitch_deg(double w, double x, double y, double z, double& roll, double& pitch);

}  // namespace hexapod
