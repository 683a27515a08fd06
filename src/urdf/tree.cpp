// The robot's frames (tree.hpp): one list of joints and their origins for the URDF and for TF.
#include "hexapod/urdf/tree.hpp"

#include "hexapod/core/units.hpp"

namespace hexapod::interop {

Iso3 base_from_frame0() { return Iso3(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitZ())); }

std::vector<TreeJoint> robot_tree(const RobotModel& model) {
  std::vector<TreeJoint> tree;
  tree.push_back({"imu_joint", "base_link", "imu_link", base_from_frame0(), -1});
  for (std::size_t leg = 0; leg < model.legs.size(); ++leg) {
    const LegSpec& spec = model.legs[leg];
    const DhRow& mount = spec.dh[0];
    const std::string mount_link = spec.name + "_mount_link";
    tree.push_back({spec.name + "_mount", "base_link", mount_link,
                    base_from_frame0() * dh_transform(mount.theta_offset, mount.d, mount.a, mount.alpha), -1});
    std::string parent = mount_link;
    Iso3 constant = Iso3::Identity();  // what lies between the parent link and this joint's Rz(q)
    for (std::size_t j = 0; j < kJointsPerLeg; ++j) {
      const DhRow& r = spec.dh[j + 1];
      const std::string child = spec.joints[j].name + "_link";
      tree.push_back({spec.joints[j].name, parent, child, constant * Eigen::AngleAxisd(r.theta_offset, Vec3::UnitZ()),
                      static_cast<int>(leg * kJointsPerLeg + j)});
      parent = child;
      constant = dh_transform(0.0, r.d, r.a, r.alpha);  // the row after its Rz(theta)
    }
    tree.push_back({spec.name + "_foot_joint", parent, spec.name + "_foot", constant, -1});
  }
  return tree;
}

Iso3 joint_pose(const TreeJoint& j, double q) {
  if (j.joint < 0) return j.origin;
  return j.origin * Eigen::AngleAxisd(q, Vec3::UnitZ());
}

}  // namespace hexapod::interop
