// URDF of the robot, generated from the robot description (frames: tree.hpp) so that RViz
// on a ROS 2 machine can show it. Joints carry exactly RobotModel::joint_names().
//
// Each leg's D-H chain (kinematics.hpp, Eq. 1: {i-1} -> {i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i))
// maps onto URDF as follows. Link "<joint>_link" is frame {i-1} turned by theta_i about z_{i-1};
// the revolute joint between them turns about its own z axis and its origin holds the constant
// part: the previous row's Tz Tx Rx followed by this row's Rz(theta_offset). Row 1 (the mount) is
// the fixed joint "<leg>_mount" from base_link, and the last row's Tz Tx Rx is the fixed
// joint "<leg>_foot_joint" to link "<leg>_foot", whose origin is the foot point of Eq. 3.
#pragma once

#include <string>

#include "hexapod/core/model.hpp"

namespace hexapod::interop {

// The URDF document (XML text) of the model, as robot robot_name.
std::string make_urdf(const RobotModel& model, const std::string& robot_name);

}  // namespace hexapod::interop
