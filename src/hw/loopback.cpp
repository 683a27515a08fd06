#include "hexapod/hw/loopback.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "hexapod/core/kinematics.hpp"

namespace hexapod::hw {
namespace {

class LoopbackBackend final : public HardwareInterface {
 public:
  LoopbackBackend(const RobotModel& model, const LoopbackOptions& o) {
    standing_pose(model, pending_);
    state_.position = pending_;
    state_.imu.gamma = o.gamma;
    state_.imu.beta = o.beta;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(o.beta, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(o.gamma, Eigen::Vector3d::UnitX()));
    state_.imu.orientation = {q.w(), q.x(), q.y(), q.z()};
    // Gravity seen by a resting accelerometer: +g along the body's up axis.
    const Eigen::Vector3d up = q.conjugate() * Eigen::Vector3d(0, 0, 9.80665);
    state_.imu.linear_acceleration = {up.x(), up.y(), up.z()};
    state_.imu.valid = true;
  }

  HwResult start() override { return HwResult::kOk; }

  HwResult read(double now, RobotState& out) override {
    const double dt = now - state_.stamp;
    for (std::size_t k = 0; k < kJoints; ++k) {
      state_.velocity[k] = dt > 0.0 && state_.seq > 0 ? (pending_[k] - state_.position[k]) / dt : 0.0;
      state_.position[k] = pending_[k];  // the previous period's command, now measured
    }
    state_.stamp = now;
    ++state_.seq;
    out = state_;
    return HwResult::kOk;
  }

  HwResult write(const JointTargets& t) override {
    for (const double q : t.position)
      if (!std::isfinite(q)) return HwResult::kFault;  // the contract of every backend
    if (t.torque_enable) pending_ = t.position;  // relaxed: joints stay where they are
    return HwResult::kOk;
  }

  void stop() override {}

  void diagnostics(std::vector<DiagStatus>& out) const override {
    out.push_back({DiagLevel::kOk, "loopback", "commanded positions echo after one period", "loopback", {}});
  }

  const char* name() const override { return "loopback"; }

 private:
  JointVector pending_{};
  RobotState state_;
};

}  // namespace

std::unique_ptr<HardwareInterface> make_loopback_backend(const RobotModel& model, const LoopbackOptions& options) {
  return std::make_unique<LoopbackBackend>(model, options);
}

}  // namespace hexapod::hw
