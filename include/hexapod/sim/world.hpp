// A loaded MuJoCo model of the robot and its world, with the indices the backend needs.
// Owns mjModel and mjData; load errors are MujocoError with MuJoCo's own message.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "hexapod/core/model.hpp"
#include "hexapod/sim/mjcf.hpp"

namespace hexapod::sim {

class SimWorld {
 public:
  // Compiles an MJCF string (from memory, through MuJoCo's virtual file system). The robot
  // description gives the joint and leg names to look up; every one must exist.
  SimWorld(const std::string& mjcf, const RobotModel& robot);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  const mjModel* model() const { return m_; }
  mjModel* model() { return m_; }
  const mjData* data() const { return d_; }
  mjData* data() { return d_; }

  // Rough ground: the height field's nodes uniform in [0, 1] of its height (2 x roughness, the geom
  // sits `roughness` below the slope's plane), drawn from t.ground_seed. Nothing for a plane.
  void fill_ground(const Perturbation& t);
  // Back to the generated standing keyframe; runs mj_forward.
  void reset_to_stand();
  // Puts q (robot joint order) into qpos, leaves the free joint, runs mj_kinematics.
  void set_joint_positions(const std::array<double, kJoints>& q);

  int qpos_adr(std::size_t k) const { return qpos_adr_[k]; }
  int dof_adr(std::size_t k) const { return dof_adr_[k]; }
  int actuator(std::size_t k) const { return actuator_[k]; }
  int foot_geom(std::size_t leg) const { return foot_geom_[leg]; }
  int foot_site(std::size_t leg) const { return foot_site_[leg]; }
  int torso_body() const { return torso_body_; }
  int torso_geom() const { return torso_geom_; }
  int ground_geom() const { return ground_geom_; }
  int imu_site() const { return imu_site_; }
  int gyro_adr() const { return gyro_adr_; }
  int accel_adr() const { return accel_adr_; }

 private:
  int id(int type, const std::string& name) const;

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::array<int, kJoints> qpos_adr_{};
  std::array<int, kJoints> dof_adr_{};
  std::array<int, kJoints> actuator_{};
  std::array<int, kLegs> foot_geom_{};
  std::array<int, kLegs> foot_site_{};
  int torso_body_ = -1, torso_geom_ = -1, ground_geom_ = -1, imu_site_ = -1, stand_key_ = -1;
  int gyro_adr_ = -1, accel_adr_ = -1;
};

}  // namespace hexapod::sim
