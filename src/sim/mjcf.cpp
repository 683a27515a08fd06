#include "hexapod/sim/mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/units.hpp"
#include "hexapod/servo/position_loop.hpp"
#include "hexapod/sim/errors.hpp"

namespace hexapod::sim {
namespace {

constexpr double kDeg = kDegToRad;

// Visual sizes only (collisions are the feet and the torso), chosen.
constexpr double kBodyHalfThickness = 0.015;  // m
constexpr double kLinkRadius = 0.010;         // m, inertia of a link as a rod of this radius

void require(bool ok, const std::string& what) {
  if (!ok) throw SimError("MJCF generation: " + what);
}

bool xml_safe_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

// Writes doubles with enough digits that the XML reproduces the D-H frames to < 1e-12 m.
struct Xml {
  std::ostringstream os;
  Xml() { os.precision(15); }
  Xml& v(const Eigen::Vector3d& x) {
    os << x.x() << ' ' << x.y() << ' ' << x.z();
    return *this;
  }
  Xml& q(const Eigen::Matrix3d& R) {
    const Eigen::Quaterniond w(R);
    os << w.w() << ' ' << w.x() << ' ' << w.y() << ' ' << w.z();
    return *this;
  }
  template <typename T>
  Xml& operator<<(const T& t) {
    os << t;
    return *this;
  }
};

Iso3 row_at_zero(const DhRow& r) { return dh_transform(r.theta_offset, r.d, r.a, r.alpha); }

// Inertia of link j as a solid rod from the body origin to the next D-H origin, about its COG,
// expressed in the body frame: MJCF fullinertia = "ixx iyy izz ixy ixz iyz".
void rod_inertia(Xml& x, double mass, const Eigen::Vector3d& link) {
  const double L = link.norm();
  const double r = kLinkRadius;
  Eigen::Matrix3d I_local = Eigen::Vector3d(mass * r * r / 2.0, mass * (3 * r * r + L * L) / 12.0,
                                            mass * (3 * r * r + L * L) / 12.0).asDiagonal();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (L > 1e-9) R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), link / L).toRotationMatrix();
  const Eigen::Matrix3d I = R * I_local * R.transpose();
  x << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' ' << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2);
}

void check_inputs(const RobotModel& model, const WorldSpec& w) {
  require(std::isfinite(w.slope_deg) && w.slope_deg >= 0.0 && w.slope_deg < 90.0,
          "slope_deg must be in [0, 90), got " + std::to_string(w.slope_deg));
  require(std::isfinite(w.slope_direction_deg), "slope_direction_deg must be finite");
  require(std::isfinite(w.foot_friction) && w.foot_friction > 0.0, "foot_friction must be > 0");
  require(std::isfinite(w.foot_radius) && w.foot_radius > 0.0 && w.foot_radius < 0.05, "foot_radius must be in (0, 0.05) m");
  require(std::isfinite(w.timestep) && w.timestep > 0.0 && w.timestep <= 0.01, "timestep must be in (0, 0.01] s");
  require(std::isfinite(w.armature) && w.armature >= 0.0, "armature must be >= 0");
  require(w.noslip_iterations >= 0 && w.noslip_iterations <= 100, "noslip_iterations must be in 0..100");
  require(w.offscreen_width > 0 && w.offscreen_height > 0, "offscreen size must be positive");
  const Perturbation& t = w.truth;
  require(std::isfinite(t.body_mass_scale) && t.body_mass_scale > 0.0, "truth.body_mass_scale must be > 0");
  for (double m : t.link_mass_scale) require(std::isfinite(m) && m > 0.0, "truth.link_mass_scale must be > 0");
  for (double c : t.body_com_offset) require(std::isfinite(c) && std::abs(c) < 0.05, "truth.body_com_offset must be within 5 cm");
  require(std::isfinite(t.ground_roughness) && t.ground_roughness >= 0.0 && t.ground_roughness < 0.05,
          "truth.ground_roughness must be in [0, 0.05) m");
  require(std::isfinite(model.body_mass) && model.body_mass > 0.0, "body_mass must be > 0 (" + model.source + ")");
  for (const LegSpec& leg : model.legs) {
    require(xml_safe_name(leg.name), "leg name '" + leg.name + "' must be letters, digits, '_' or '-'");
    for (const JointSpec& j : leg.joints) {
      require(xml_safe_name(j.name), "joint name '" + j.name + "' must be letters, digits, '_' or '-'");
      require(j.mass > 0.0 && std::isfinite(j.bias), "joint " + j.name + ": mass must be > 0 and bias finite");
      require(j.lower < j.upper, "joint " + j.name + ": lower limit must be below upper");
      require(j.max_torque > 0.0 && j.max_velocity > 0.0, "joint " + j.name + ": max_torque and max_velocity must be > 0");
    }
  }
}

// 8 m x 8 m at 5 cm spacing (kHeightFieldNodes a side); MuJoCo 2.2 takes no heights in the XML:
// SimWorld::fill_ground writes them after loading.
void write_hfield(Xml& x, const Perturbation& t) {
  x << "    <hfield name=\"" << kGroundHField << "\" nrow=\"" << kHeightFieldNodes << "\" ncol=\"" << kHeightFieldNodes
    << "\" size=\"4 4 " << 2.0 * t.ground_roughness << " 0.05\"/>\n";
}

void write_leg(Xml& x, const LegSpec& leg, std::size_t leg_index, const WorldSpec& w) {
  // Body of joint row j (j = 2..4) sits at frame {j-1}, expressed in its parent's frame {j-2}
  // at q = 0 of the parent joint (the parent hinge adds Rz(q)). Row 1 is the fixed mount.
  int open = 0;
  for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
    const JointSpec& js = leg.joints[j];
    const double mass = js.mass * w.truth.link_mass_scale[leg_index * kJointsPerLeg + j];
    const Iso3 place = row_at_zero(leg.dh[j]);
    const Iso3 next = row_at_zero(leg.dh[j + 1]);  // frame {j+1} in this body (q = 0)
    const Eigen::Vector3d cog = next * Eigen::Vector3d(-js.bias, 0.0, 0.0);
    // The DC motor line's speed term (servo library, shared with the bus emulator).
    const double damping = servo::back_emf_damping(servo::MotorSpec{js.max_torque, js.max_velocity, 0.0});
    const std::string in(6 + 2 * j, ' ');  // nested bodies, indented for the reader of the XML
    x << in << "<body name=\"" << link_body_name(js) << "\" pos=\"";
    x.v(place.translation()) << "\" quat=\"";
    x.q(place.rotation()) << "\">\n";
    x << in << "  <joint name=\"" << js.name << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\""
      << js.lower << ' ' << js.upper << "\" damping=\"" << damping << "\" armature=\"" << w.armature << "\"/>\n";
    x << in << "  <inertial pos=\"";
    x.v(cog) << "\" mass=\"" << mass << "\" fullinertia=\"";
    rod_inertia(x, mass, next.translation());
    x << "\"/>\n";
    x << in << "  <geom name=\"" << js.name << "_geom\" type=\"capsule\" fromto=\"0 0 0 ";
    x.v(next.translation()) << "\" size=\"" << (j == 2 ? 0.007 : 0.012) << "\" material=\""
                            << (js.servo == ServoType::RX64 ? "rx64" : "rx28") << "\" contype=\"0\" conaffinity=\"0\"/>\n";
    ++open;
    if (j == 2) {
      x << in << "  <geom name=\"" << foot_name(leg) << "\" type=\"sphere\" pos=\"";
      x.v(next.translation()) << "\" size=\"" << w.foot_radius << "\" material=\"foot\" contype=\"1\" conaffinity=\"0\""
                              << " condim=\"3\" friction=\"" << w.foot_friction << " 0.005 0.0001\"/>\n";
      x << in << "  <site name=\"" << foot_name(leg) << "\" pos=\"";
      x.v(next.translation()) << "\" size=\"0.004\"/>\n";
    }
  }
  for (; open > 0; --open) x << std::string(4 + 2 * static_cast<std::size_t>(open), ' ') << "</body>\n";
}

}  // namespace

bool Perturbation::nominal() const {
  for (double m : link_mass_scale)
    if (m != 1.0) return false;
  return body_mass_scale == 1.0 && body_com_offset == std::array<double, 3>{} && ground_roughness == 0.0;
}

std::string link_body_name(const JointSpec& joint) { return joint.name + "_link"; }
std::string foot_name(const LegSpec& leg) { return leg.name + "_foot"; }

Eigen::Matrix3d slope_rotation(const WorldSpec& w) {
  // Tilt about the horizontal axis across the uphill direction: the smallest rotation taking
  // Z to the slope normal, so the robot keeps its heading as closely as the slope allows.
  const Eigen::Vector3d across = Eigen::AngleAxisd(w.slope_direction_deg * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  return Eigen::AngleAxisd(w.slope_deg * kDeg, across).toRotationMatrix();
}
Eigen::Vector3d uphill_direction(const WorldSpec& w) {
  return slope_rotation(w) * (Eigen::AngleAxisd(w.slope_direction_deg * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY());
}
Eigen::Vector3d slope_normal(const WorldSpec& w) { return slope_rotation(w) * Eigen::Vector3d::UnitZ(); }

std::string generate_mjcf(const RobotModel& model, const WorldSpec& w) {
  check_inputs(model, w);
  JointVector q_stand{};
  const IkStatus ik = standing_pose(model, q_stand);
  require(ik == IkStatus::kOk, std::string("standing pose of ") + model.source + ": " + to_string(ik));

  // Start standing on the slope, body parallel to it, the lowest foot sphere touching it.
  double lowest = 0.0;
  for (std::size_t i = 0; i < kLegs; ++i) lowest = std::min(lowest, foot_position(model.legs[i], leg_angles(q_stand, i)).z());
  const Eigen::Matrix3d R_s = slope_rotation(w);
  const Eigen::Vector3d p0 = R_s * Eigen::Vector3d(0.0, 0.0, -lowest + w.foot_radius + 0.0005 + w.truth.ground_roughness);

  // Hexagonal torso through the leg mounts (row 1 of each leg).
  Xml mesh;
  for (const LegSpec& leg : model.legs) {
    const Eigen::Vector3d m = row_at_zero(leg.dh[0]).translation();
    mesh.v(Eigen::Vector3d(m.x(), m.y(), kBodyHalfThickness)) << "  ";
    mesh.v(Eigen::Vector3d(m.x(), m.y(), -kBodyHalfThickness)) << "  ";
  }
  double r_body = 0.0;
  for (const LegSpec& leg : model.legs) r_body = std::max(r_body, row_at_zero(leg.dh[0]).translation().norm());
  const double m0 = model.body_mass * w.truth.body_mass_scale;
  const double h = 2 * kBodyHalfThickness;

  Xml x;
  x << "<!-- Generated by hexapod::sim::generate_mjcf from " << model.source << "; do not edit. -->\n";
  x << "<mujoco model=\"hexapod\">\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n";
  // Elliptic cone + impratio: the pyramidal default lets feet creep downhill; the
  // no-slip pass removes the remaining soft-contact creep (0.56 mm/s on 26 deg without it).
  x << "  <option timestep=\"" << w.timestep << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\" noslip_iterations=\""
    << w.noslip_iterations << "\" gravity=\"0 0 -9.81\"/>\n";
  x << "  <size nconmax=\"100\" njmax=\"600\" nstack=\"1000000\"/>\n";
  x << "  <visual>\n    <global offwidth=\"" << w.offscreen_width << "\" offheight=\"" << w.offscreen_height << "\"/>\n"
    << "    <quality shadowsize=\"2048\"/>\n    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.5 0.5 0.5\"/>\n  </visual>\n";
  x << "  <asset>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.9\" rgb2=\"0.1 0.15 0.25\" width=\"256\" height=\"256\"/>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.75 0.72 0.65\" rgb2=\"0.55 0.52 0.46\" width=\"512\" height=\"512\"/>\n"
    << "    <material name=\"ground\" texture=\"grid\" texrepeat=\"16 16\"/>\n"
    << "    <material name=\"body\" rgba=\"0.2 0.35 0.6 1\"/>\n"
    << "    <material name=\"rx28\" rgba=\"0.15 0.15 0.15 1\"/>\n"
    << "    <material name=\"rx64\" rgba=\"0.3 0.3 0.3 1\"/>\n"
    << "    <material name=\"foot\" rgba=\"0.8 0.3 0.1 1\"/>\n";
  x << "    <mesh name=\"torso\" vertex=\"" << mesh.os.str() << "\"/>\n";
  if (w.truth.ground_roughness > 0.0) write_hfield(x, w.truth);
  x << "  </asset>\n";
  x << "  <worldbody>\n";
  x << "    <light name=\"sun\" directional=\"true\" pos=\"0 0 3\" dir=\"0.3 0.2 -1\" castshadow=\"true\"/>\n";
  if (w.truth.ground_roughness > 0.0) {
    // Rough ground: a height field in the slope's plane, its surface within +-roughness of it.
    x << "    <geom name=\"" << kGroundGeom << "\" type=\"hfield\" hfield=\"" << kGroundHField << "\" pos=\"";
    x.v(R_s * Eigen::Vector3d(0.0, 0.0, -w.truth.ground_roughness)) << "\" quat=\"";
  } else {
    x << "    <geom name=\"" << kGroundGeom << "\" type=\"plane\" size=\"4 4 0.05\" quat=\"";
  }
  x.q(R_s) << "\" material=\"ground\" contype=\"1\" conaffinity=\"1\" condim=\"3\" friction=\"" << w.foot_friction
           << " 0.005 0.0001\"/>\n";
  x << "    <body name=\"" << kTorsoBody << "\" pos=\"";
  x.v(p0) << "\" quat=\"";
  x.q(R_s) << "\">\n";
  x << "      <freejoint name=\"root\"/>\n";
  x << "      <inertial pos=\"" << w.truth.body_com_offset[0] << ' ' << w.truth.body_com_offset[1] << ' '
    << w.truth.body_com_offset[2] << "\" mass=\"" << m0 << "\" diaginertia=\"" << m0 * (3 * r_body * r_body + h * h) / 12.0 << ' '
    << m0 * (3 * r_body * r_body + h * h) / 12.0 << ' ' << m0 * r_body * r_body / 2.0 << "\"/>\n";
  // The torso collides with the ground only (conaffinity 0): its contact means overturned.
  x << "      <geom name=\"" << kTorsoGeom << "\" type=\"mesh\" mesh=\"torso\" material=\"body\" contype=\"1\" conaffinity=\"0\"/>\n";
  x << "      <site name=\"" << kImuSite << "\" pos=\"0 0 0\" size=\"0.006\"/>\n";
  for (std::size_t i = 0; i < kLegs; ++i) write_leg(x, model.legs[i], i, w);
  x << "    </body>\n  </worldbody>\n";
  x << "  <actuator>\n";
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& js = model.joint(k);
    // Torque actuators: the servo's position loop runs in SimBackend (speed limit, quantisation,
    // latency); the force range is the servo's stall torque.
    x << "    <motor name=\"" << js.name << "\" joint=\"" << js.name << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\""
      << -js.max_torque << ' ' << js.max_torque << "\" forcelimited=\"true\" forcerange=\"" << -js.max_torque << ' '
      << js.max_torque << "\"/>\n";
  }
  x << "  </actuator>\n";
  x << "  <sensor>\n    <gyro name=\"imu_gyro\" site=\"" << kImuSite << "\"/>\n    <accelerometer name=\"imu_acc\" site=\""
    << kImuSite << "\"/>\n  </sensor>\n";
  x << "  <keyframe>\n    <key name=\"" << kStandKey << "\" qpos=\"";
  x.v(p0) << ' ';
  x.q(R_s);
  for (double qk : q_stand) x << ' ' << qk;
  x << "\"/>\n  </keyframe>\n</mujoco>\n";
  return x.os.str();
}

}  // namespace hexapod::sim
