// The planned sit a hold escalates to when it outlasts its bound (GatewayCore): the feet stay
// where they are and the body goes down along the vertical at a bounded speed, so the vertical
// projection of the COG does not move and stays inside the support polygon it was in; it stops
// with the chest sit_height above the feet's plane (or where a leg's inverse kinematics runs out),
// and then torque goes off.
#pragma once

#include <array>

#include "hexapod/core/kinematics.hpp"

namespace hexapod::supervisor {

class PlannedSit {
 public:
  PlannedSit(const RobotModel& model, double speed, double sit_height);

  // Begins from the joints q (finite) and the vertical "up" in {0} (unit; the body's z axis when
  // the attitude is unknown). False, and nothing begun, when q gives no foot below the chest.
  bool begin(const JointVector& q, const Vec3& up);
  // The joint targets t s after begin(): the body lowered by min(speed t, drop()), or as far as
  // every leg could follow.
  const JointVector& at(double t);
  bool lowered(double t) const { return speed_ * t >= drop_ || stuck_; }  // no lower to go
  double drop() const { return drop_; }      // m along the vertical, planned
  double lowered_by() const { return dz_; }  // m, reached so far
  bool stuck() const { return stuck_; }      // a leg's IK ran out before drop()

 private:
  const RobotModel& model_;
  double speed_, sit_height_;
  std::array<Vec3, kLegs> feet_{};  // in {0} at begin()
  Vec3 up_{0.0, 0.0, 1.0};
  double drop_ = 0.0, dz_ = 0.0;
  bool stuck_ = false;
  JointVector q_{};
};

}  // namespace hexapod::supervisor
