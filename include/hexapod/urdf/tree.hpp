// The robot's frames as URDF and TF name them, one list for both so that the robot_description a
// ROS 2 machine shows and the /tf the robot publishes cannot disagree.
//
// REP-103: base_link is X forward, Y left, Z up. The paper's frame {0} (kinematics.hpp) is X right,
// Y forward, Z up, so base_link = {0} turned by +90 deg about Z: p_base = Rz(-90 deg) p_0. imu_link
// keeps {0}'s axes (the IMU's quaternion is {0}'s attitude), so it is fixed to base_link by that
// same turn. Each leg's chain below base_link is the D-H chain described in urdf.hpp.
#pragma once

#include <string>
#include <vector>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"

namespace hexapod::interop {

// p_base = base_from_frame0() * p_0.
Iso3 base_from_frame0();

struct TreeJoint {
  std::string name;    // URDF joint name: RobotModel's joint name for a revolute joint
  std::string parent;  // link names, unprefixed
  std::string child;
  Iso3 origin;         // parent -> child at q = 0
  int joint = -1;      // index in JointVector of a revolute joint (about its own z), -1: fixed
};

// Every joint of the tree under base_link, each after its parent.
std::vector<TreeJoint> robot_tree(const RobotModel& model);

// parent -> child for joint angle q (rad); q is ignored for a fixed joint.
Iso3 joint_pose(const TreeJoint& j, double q);

}  // namespace hexapod::interop
