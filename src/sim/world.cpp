#include "hexapod/sim/world.hpp"

#include <cstring>
#include <random>

#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/mjcf.hpp"

namespace hexapod::sim {

SimWorld::SimWorld(const std::string& mjcf, const RobotModel& robot) {
  install_mujoco_handlers();
  // mjVFS holds 2000 names of 1000 bytes: far too big for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "hexapod.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(mjcf.size())) != 0)
    throw MujocoError("MuJoCo: could not allocate the in-memory model file");
  const int f = mj_findFileVFS(vfs.get(), file);
  std::memcpy(vfs->filedata[f], mjcf.data(), mjcf.size());
  char error[1000] = "";
  m_ = mj_loadXML(file, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m_ == nullptr) throw MujocoError(std::string("MuJoCo: model does not load: ") + error);
  d_ = mj_makeData(m_);
  if (d_ == nullptr) {
    mj_deleteModel(m_);
    throw MujocoError("MuJoCo: mj_makeData failed");
  }
  try {
    for (std::size_t k = 0; k < kJoints; ++k) {
      const std::string& name = robot.joint(k).name;
      const int j = id(mjOBJ_JOINT, name);
      qpos_adr_[k] = m_->jnt_qposadr[j];
      dof_adr_[k] = m_->jnt_dofadr[j];
      actuator_[k] = id(mjOBJ_ACTUATOR, name);
    }
    for (std::size_t i = 0; i < kLegs; ++i) {
      foot_geom_[i] = id(mjOBJ_GEOM, foot_name(robot.legs[i]));
      foot_site_[i] = id(mjOBJ_SITE, foot_name(robot.legs[i]));
    }
    torso_body_ = id(mjOBJ_BODY, kTorsoBody);
    torso_geom_ = id(mjOBJ_GEOM, kTorsoGeom);
    ground_geom_ = id(mjOBJ_GEOM, kGroundGeom);
    imu_site_ = id(mjOBJ_SITE, kImuSite);
    stand_key_ = id(mjOBJ_KEY, kStandKey);
    gyro_adr_ = m_->sensor_adr[id(mjOBJ_SENSOR, "imu_gyro")];
    accel_adr_ = m_->sensor_adr[id(mjOBJ_SENSOR, "imu_acc")];
  } catch (...) {
    mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
  reset_to_stand();
}

SimWorld::~SimWorld() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

int SimWorld::id(int type, const std::string& name) const {
  const int i = mj_name2id(m_, type, name.c_str());
  if (i < 0) throw SimError("simulator model has no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  return i;
}

void SimWorld::reset_to_stand() {
  mj_resetDataKeyframe(m_, d_, stand_key_);
  mj_forward(m_, d_);
}

void SimWorld::set_joint_positions(const std::array<double, kJoints>& q) {
  for (std::size_t k = 0; k < kJoints; ++k) d_->qpos[qpos_adr_[k]] = q[k];
  mj_kinematics(m_, d_);
}

void SimWorld::fill_ground(const Perturbation& t) {
  if (t.ground_roughness <= 0.0) return;
  const int h = mj_name2id(m_, mjOBJ_HFIELD, kGroundHField);
  if (h < 0) throw SimError("rough ground: no height field '" + std::string(kGroundHField) + "' in the model");
  std::mt19937_64 rng(t.ground_seed * 0x9E3779B97F4A7C15ull + 3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int n = m_->hfield_nrow[h] * m_->hfield_ncol[h];
  for (int i = 0; i < n; ++i) m_->hfield_data[m_->hfield_adr[h] + i] = u(rng);
  mj_forward(m_, d_);
}

}  // namespace hexapod::sim
