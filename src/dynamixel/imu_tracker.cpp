#include "hexapod/dynamixel/imu_tracker.hpp"

#include <cmath>

namespace hexapod::wit {

namespace {
// Z-Y-X Euler angles (yaw phi, pitch beta, roll gamma) -> quaternion w x y z.
std::array<double, 4> quaternion_from_euler(double gamma, double beta, double phi) {
  const double cr = std::cos(gamma / 2), sr = std::sin(gamma / 2);
  const double cp = std::cos(beta / 2), sp = std::sin(beta / 2);
  const double cy = std::cos(phi / 2), sy = std::sin(phi / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}
}  // namespace

void ImuTracker::apply(const WitFrame& f, double now) {
  last_frame_ = now;
  switch (static_cast<FrameType>(f.type)) {
    case FrameType::kAcceleration:
      for (std::size_t i = 0; i < 3; ++i) sample_.linear_acceleration[i] = f.v[i] * kAccelScale;
      temperature_ = f.v[3] / 100.0;
      break;
    case FrameType::kAngularVelocity:
      for (std::size_t i = 0; i < 3; ++i) sample_.angular_velocity[i] = f.v[i] * kGyroScale;
      break;
    case FrameType::kAngle:
      sample_.gamma = f.v[0] * kAngleScale;
      sample_.beta = f.v[1] * kAngleScale;
      sample_.phi = f.v[2] * kAngleScale;
      if (!have_quaternion_) sample_.orientation = quaternion_from_euler(sample_.gamma, sample_.beta, sample_.phi);
      last_attitude_ = now;
      break;
    case FrameType::kQuaternion: {
      std::array<double, 4> q{};
      double n2 = 0.0;
      for (std::size_t i = 0; i < 4; ++i) {
        q[i] = f.v[i] * kQuatScale;
        n2 += q[i] * q[i];
      }
      if (n2 > 0.25) {  // a zero quaternion is not an attitude; keep the Euler one
        const double n = std::sqrt(n2);
        for (double& c : q) c /= n;
        sample_.orientation = q;
        have_quaternion_ = true;
        last_attitude_ = now;
        last_quaternion_ = now;
      }
      break;
    }
    default:
      break;  // time, magnetometer, ...: not used
  }
}

bool ImuTracker::stale(double now) const {
  return now - last_attitude_ > stale_timeout_ || (have_quaternion_ && now - last_quaternion_ > stale_timeout_);
}

const hw::ImuSample& ImuTracker::sample(double now) {
  sample_.valid = !stale(now);
  return sample_;
}

}  // namespace hexapod::wit
