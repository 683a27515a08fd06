// The simulated IMU at the chest centre: attitude as Eq. 7 uses it, R_p = Rz(phi) Ry(beta) Rx(gamma),
// gyro and accelerometer in the body frame (the accelerometer includes gravity, as a real one),
// each with Gaussian noise from a seeded generator (MuJoCo adds none).
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "hexapod/hw/hardware.hpp"

namespace hexapod::sim {

struct ImuAngles {
  double gamma = 0.0;  // about X
  double beta = 0.0;   // about Y
  double phi = 0.0;    // about Z
};
// Inverse of Eq. 7 (beta in [-90, 90] deg).
ImuAngles imu_angles(const Eigen::Matrix3d& R_p);

struct ImuNoise {
  double angle = 0.0;  // rad
  double gyro = 0.0;   // rad/s
  double accel = 0.0;  // m/s^2
  double gamma_bias = 0.0, beta_bias = 0.0, phi_bias = 0.0;  // rad, constant: a mounting or calibration error
};

class ImuModel {
 public:
  ImuModel(const ImuNoise& noise, std::uint64_t seed) : noise_(noise), rng_(seed) {}
  // R_p of {0} in the world; gyro and accel already in the body frame, noise-free.
  void sample(const Eigen::Matrix3d& R_p, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, hw::ImuSample& out);

 private:
  double gauss(double sigma);
  ImuNoise noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace hexapod::sim
