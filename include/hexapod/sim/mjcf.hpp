// MJCF (MuJoCo XML) generated from the robot description: the only robot model the simulator
// uses, so there is no hand-written robot XML to drift from config/robot.yaml.
//
// Geometry follows the D-H frames exactly (Eq. 1): the body moved by joint row j sits at frame
// {j-1} with its hinge on z_{j-1}, so q = 0 in MuJoCo is q = 0 in hexapod::leg_forward. Link j's
// mass m_ij sits at -bias_j on x of frame {j+1} (Eqs. 9-11, as hexapod::robot_cog uses them);
// the body mass m_0 at the origin of {0}. Joint limits, servo torque limits (JointSpec) and the
// damping of the servo's motor line (stall torque / no-load speed) come from the description.
//
// The world: a plane inclined by slope_deg whose uphill direction seen from above is
// Rz(slope_direction) * (0, 1, 0); the robot starts at the origin heading +Y with its body
// parallel to the slope (rotation R_s, the tilt about the horizontal axis across the uphill
// direction), so with slope_direction = 0 it faces straight uphill and R_s = Rx(slope). The
// slope is in the XML because MuJoCo 2.2 ignores run-time pose changes of world-fixed geoms.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "hexapod/core/model.hpp"

namespace hexapod::sim {

// How the simulated robot and ground differ from the description the controller runs (a
// randomised world, world_draw.hpp): the physics get these, the controller's model does not.
struct Perturbation {
  double body_mass_scale = 1.0;                 // m_0 x this
  std::array<double, kJoints> link_mass_scale;  // m_ij x this, joint order
  std::array<double, 3> body_com_offset{};      // m, the body's centre of mass in {0}
  double ground_roughness = 0.0;                // m, the ground's bumps within +-this; 0: a plane
  std::uint64_t ground_seed = 1;                // which bumps
  Perturbation() { link_mass_scale.fill(1.0); }
  bool nominal() const;
};

struct WorldSpec {
  double slope_deg = 0.0;            // incline, 0 <= slope < 90
  double slope_direction_deg = 0.0;  // uphill direction about Z from the robot's heading (+Y), CCW
  double foot_friction = 0.9;        // sliding mu of the foot pads (chosen: rubber on wood)
  double foot_radius = 0.01;         // m, sphere at the D-H foot point (chosen)
  double timestep = 0.001;           // s, physics step
  int noslip_iterations = 3;         // MuJoCo's no-slip pass: stops soft-contact creep on slopes
  double armature = 0.002;           // kg m^2, reflected rotor inertia of a geared RX servo (chosen)
  Perturbation truth;                // nominal: the description itself
  int offscreen_width = 1600;        // largest picture render_png can make
  int offscreen_height = 1200;
};

// Throws SimError naming the field when the spec or the robot cannot be expressed.
std::string generate_mjcf(const RobotModel& model, const WorldSpec& world);

// Ground rotation R_s (slope frame in the world) and the unit vectors of the incline.
Eigen::Matrix3d slope_rotation(const WorldSpec& world);
Eigen::Vector3d uphill_direction(const WorldSpec& world);   // in the slope plane
Eigen::Vector3d slope_normal(const WorldSpec& world);

// Names used in the generated XML.
inline constexpr const char* kTorsoBody = "torso";
inline constexpr const char* kTorsoGeom = "torso";
inline constexpr const char* kGroundGeom = "slope";
inline constexpr const char* kGroundHField = "ground";  // rough ground only
inline constexpr int kHeightFieldNodes = 161;
inline constexpr const char* kImuSite = "imu";
inline constexpr const char* kStandKey = "stand";
std::string link_body_name(const JointSpec& joint);  // body moved by the joint
std::string foot_name(const LegSpec& leg);           // foot geom and site

}  // namespace hexapod::sim
