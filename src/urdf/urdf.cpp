#include "hexapod/urdf/urdf.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/units.hpp"
#include "hexapod/urdf/tree.hpp"

namespace hexapod::interop {
namespace {

// Numbers in the XML: 17 significant digits, so they read back as the same double; tiny round-off
// printed as 0.
std::string num(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string origin(const Iso3& T) {
  const Vec3 p = T.translation();
  const Vec3 ypr = T.rotation().eulerAngles(2, 1, 0);  // R = Rz(yaw) Ry(pitch) Rx(roll), URDF's rpy
  return "<origin xyz=\"" + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\" rpy=\"" + num(ypr[2]) + " " +
         num(ypr[1]) + " " + num(ypr[0]) + "\"/>";
}

// A link of length a along its x axis: a thin box for RViz, and the mass m_ij at bias_j (Eqs. 9-11)
// with the inertia of that box (URDF needs a positive inertia for a massive link).
void link(std::ostringstream& out, const std::string& name, double length, double mass, double bias) {
  constexpr double kWidth = 0.02;  // m, drawn width of a leg segment
  const double l = std::max(length, kWidth);
  const double ixx = mass * (2 * kWidth * kWidth) / 12.0, iyy = mass * (l * l + kWidth * kWidth) / 12.0;
  out << "  <link name=\"" << name << "\">\n"
      << "    <visual><origin xyz=\"" << num(length / 2) << " 0 0\" rpy=\"0 0 0\"/>"
      << "<geometry><box size=\"" << num(l) << " " << num(kWidth) << " " << num(kWidth) << "\"/></geometry></visual>\n"
      << "    <inertial><origin xyz=\"" << num(bias) << " 0 0\" rpy=\"0 0 0\"/><mass value=\"" << num(mass) << "\"/>"
      << "<inertia ixx=\"" << num(ixx) << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << num(iyy) << "\" iyz=\"0\" izz=\"" << num(iyy)
      << "\"/></inertial>\n"
      << "  </link>\n";
}

void fixed_joint(std::ostringstream& out, const std::string& name, const std::string& parent, const std::string& child,
                 const Iso3& T) {
  out << "  <joint name=\"" << name << "\" type=\"fixed\">\n    " << origin(T) << "\n    <parent link=\"" << parent
      << "\"/>\n    <child link=\"" << child << "\"/>\n  </joint>\n";
}

}  // namespace

std::string make_urdf(const RobotModel& model, const std::string& robot_name) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- Generated from " << model.source << " by hexapod_urdf: do not edit. base_link: chest centre, "
      << "X forward, Y left, Z up (REP-103); imu_link has the paper's frame {0} axes (X right, Y forward); "
      << "joint names as on /<namespace>/joint_states. -->\n"
      << "<robot name=\"" << robot_name << "\">\n";
  double body_radius = 0.0;
  for (const auto& leg : model.legs) body_radius = std::max(body_radius, leg.dh[0].a);
  const double body_i = model.body_mass * body_radius * body_radius / 4.0;
  out << "  <link name=\"base_link\">\n"
      << "    <visual><geometry><cylinder radius=\"" << num(body_radius) << "\" length=\"0.03\"/></geometry></visual>\n"
      << "    <inertial><mass value=\"" << num(model.body_mass) << "\"/><inertia ixx=\"" << num(body_i)
      << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << num(body_i) << "\" iyz=\"0\" izz=\"" << num(2 * body_i) << "\"/></inertial>\n"
      << "  </link>\n";
  for (const TreeJoint& j : robot_tree(model)) {
    if (j.joint < 0) {
      out << "  <link name=\"" << j.child << "\"/>\n";
      fixed_joint(out, j.name, j.parent, j.child, j.origin);
      continue;
    }
    const auto k = static_cast<std::size_t>(j.joint);
    const JointSpec& js = model.joint(k);
    link(out, j.child, model.legs[k / kJointsPerLeg].dh[k % kJointsPerLeg + 1].a, js.mass, js.bias);
    out << "  <joint name=\"" << j.name << "\" type=\"revolute\">\n    " << origin(j.origin) << "\n"
        << "    <parent link=\"" << j.parent << "\"/>\n    <child link=\"" << j.child << "\"/>\n"
        << "    <axis xyz=\"0 0 1\"/>\n"
        << "    <limit lower=\"" << num(js.lower) << "\" upper=\"" << num(js.upper) << "\" effort=\"" << num(js.max_torque)
        << "\" velocity=\"" << num(js.max_velocity) << "\"/>\n  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace hexapod::interop
