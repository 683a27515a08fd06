#include "hexapod/sim/imu.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace hexapod::sim {

ImuAngles imu_angles(const Eigen::Matrix3d& R) {
  // R = Rz(phi) Ry(beta) Rx(gamma): R(2,0) = -sin(beta), R(2,1) = cos(beta) sin(gamma), ...
  ImuAngles a;
  a.beta = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  a.gamma = std::atan2(R(2, 1), R(2, 2));
  a.phi = std::atan2(R(1, 0), R(0, 0));
  return a;
}

double ImuModel::gauss(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

void ImuModel::sample(const Eigen::Matrix3d& R_p, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                      hw::ImuSample& out) {
  const ImuAngles a = imu_angles(R_p);
  out.gamma = a.gamma + noise_.gamma_bias + gauss(noise_.angle);
  out.beta = a.beta + noise_.beta_bias + gauss(noise_.angle);
  out.phi = a.phi + noise_.phi_bias + gauss(noise_.angle);
  // The quaternion is the noisy attitude too, so both forms of the sample agree.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(out.phi, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(out.beta, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(out.gamma, Eigen::Vector3d::UnitX());
  out.orientation = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 3; ++i) {
    out.angular_velocity[i] = gyro[i] + gauss(noise_.gyro);
    out.linear_acceleration[i] = accel[i] + gauss(noise_.accel);
  }
  out.valid = true;
}

}  // namespace hexapod::sim
