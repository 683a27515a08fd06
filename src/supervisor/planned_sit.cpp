#include "hexapod/supervisor/planned_sit.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::supervisor {

PlannedSit::PlannedSit(const RobotModel& model, double speed, double sit_height)
    : model_(model), speed_(speed), sit_height_(sit_height) {}

bool PlannedSit::begin(const JointVector& q, const Vec3& up) {
  double height = 0.0;  // of the chest above the feet, along {0}'s z
  for (std::size_t i = 0; i < kLegs; ++i) {
    feet_[i] = foot_position(model_.legs[i], leg_angles(q, i));
    height -= feet_[i].z() / kLegs;
  }
  up_ = up.allFinite() && up.z() > 0.1 ? up.normalized() : Vec3(0.0, 0.0, 1.0);
  if (!(height > 0.0)) return false;
  // The feet rise in {0} by dz along up: the chest's height over them falls by dz * up.z.
  drop_ = std::max(0.0, (height - sit_height_) / up_.z());
  dz_ = 0.0;
  stuck_ = false;
  q_ = q;
  return true;
}

const JointVector& PlannedSit::at(double t) {
  const double want = std::min(std::max(0.0, speed_ * t), drop_);
  if (stuck_ || want <= dz_) return q_;
  JointVector q = q_;
  for (std::size_t i = 0; i < kLegs; ++i) {
    LegAngles leg{};
    if (leg_inverse(model_.legs[i], feet_[i] + want * up_, leg) != IkStatus::kOk) {
      stuck_ = true;  // as low as every leg can follow: stay at the last reachable height
      return q_;
    }
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) q[i * kJointsPerLeg + j] = leg[j];
  }
  q_ = q;
  dz_ = want;
  return q_;
}

}  // namespace hexapod::supervisor
