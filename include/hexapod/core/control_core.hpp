// One control tick of the method (Sections 3.1-3.3), with no DDS, serial or simulator types:
// measured joints and IMU -> forward kinematics -> COG, support polygon, ideal COG, S_m ->
// posture controller -> tripod gait -> inverse kinematics + compensation -> joint goals.
// All buffers are members sized from the model: tick() never allocates.
#pragma once

#include <cstdint>

#include "hexapod/core/gait.hpp"
#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/core/stability.hpp"

namespace hexapod {

struct Stability {
  Vec3 cog = Vec3::Zero();          // m, robot COG in {G} (Eq. 12)
  Vec2 cog_projection = Vec2::Zero();  // m, (x_r, y_r)
  Vec2 ideal_cog = Vec2::Zero();    // m, (x_i, y_i), centroid of the support polygon
  SupportPolygon polygon;           // m, {G}, counter-clockwise
  double margin = 0.0;              // m, S_m (negative: outside)
  Vec2 e = Vec2::Zero();            // m, (e_x, e_y)
  Vec2 e_dot = Vec2::Zero();        // m/s
  Vec2 delta_theta = Vec2::Zero();  // deg (positional law) or deg/s (integrating), Eqs. 13-14
  Vec2 theta_c = Vec2::Zero();      // rad, compensation applied (body shift or leg angles, see model.hpp)
  bool statically_stable = false;   // S_m > 0
  GaitPhase phase = GaitPhase::kRelaxed;
  SupportSet support = SupportSet::kNone;
  std::array<bool, kLegs> supporting{};  // the legs of the polygon
  ControllerMode controller = ControllerMode::kNone;
};

// Stability of a configuration: FK (Eqs. 1-3), R_p (Eq. 7), feet in {G} (Eq. 8), COG (Eqs.
// 9-12), hull, centroid, margin. phi is taken as 0: {G} turns with the body about Z.
void compute_stability(const RobotModel& model, const JointVector& q, double gamma, double beta,
                       const std::array<bool, kLegs>& supporting, RobotFrames& frames, Stability& out);

class ControlCore {
 public:
  ControlCore(const RobotModel& model, ControllerMode mode, const GainSchedule* fuzzy,
              PostureOptions options = {});

  CommandResult command(GaitCommandType type, const GaitParams& params);
  void set_controller(ControllerMode mode);
  // The step 2 guard (Fig. 20) runs with any controller; on: also with none (the study's
  // guard-only baseline, which tells the guard's share from the compensation's).
  void set_guard_always(bool on) { guard_always_ = on; }
  // Sensor data missing: the gait holds its stance and reports the fault until a new command.
  void sensor_fault(const char* reason) { gait_.fault(reason); }

  // gamma, beta: IMU roll and pitch (rad). dt: seconds since the previous tick.
  // attitude_known false (no IMU sample yet): the gait does not advance, the step 2 guard is
  // not met and the controller does not run; the stance is held.
  void tick(const JointVector& q_measured, double gamma, double beta, double dt,
            JointVector& q_goal, Stability& out, bool attitude_known = true);

  const Gait& gait() const { return gait_; }
  const PostureController& posture() const { return posture_; }
  std::uint64_t ik_failures() const { return ik_failures_; }
  std::uint64_t shift_limited() const { return shift_limited_; }  // ticks the body shift hit the workspace

 private:
  int solve_legs(const Vec3& shift, JointVector& q_goal, int* failed) const;
  void apply_leg_angles(JointVector& q_goal) const;
  void solve_body_shift(JointVector& q_goal);

  const RobotModel& model_;
  Gait gait_;
  PostureController posture_;
  bool guard_always_ = false;
  RobotFrames frames_;
  FootTargets feet_;
  JointVector q_last_{};
  std::array<bool, kLegs> e_polygon_{};  // the legs of the polygon e was measured against last tick
  std::uint64_t ik_failures_ = 0;
  std::uint64_t shift_limited_ = 0;
};

}  // namespace hexapod
