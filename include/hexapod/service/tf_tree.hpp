// What hexapod_state_publisher sends to RViz and Foxglove, as pure functions of the robot's data:
// the TF tree of the robot description (hexapod/urdf/tree.hpp) with every frame name prefixed,
// and the paper's stability picture (Figs. 13-15) as markers.
//
// Frames: <prefix>G is the root, the gravity-aligned frame {G} of the stability computation
// (origin at the chest centre, Z up against gravity, X and Y as frame {0}'s turned by the IMU's
// roll and pitch only: Eq. 7 with phi = 0). <prefix>base_link is its child, turned by
// R_p(gamma, beta) Rz(+90 deg) (base_link is REP-103's X forward), and the leg links hang below it.
// StabilityState's points are in {G}, so the markers are drawn in <prefix>G unchanged.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/dds/types.hpp"
#include "hexapod/urdf/tree.hpp"

namespace hexapod::service {

class TfTree {
 public:
  TfTree(const RobotModel& model, std::string prefix);

  // The fixed joints (imu_link, the leg mounts, the feet), for /tf_static.
  void fill_static(const builtin_interfaces::msg::Time& stamp, tf2_msgs::msg::TFMessage& out) const;

  // The revolute joints at q (rad), for /tf. A joint whose q is not finite (a servo that does not
  // answer) is left out, so its links go stale in a listener rather than showing a made-up pose.
  // With attitude_valid, G -> base_link from the IMU's roll gamma and pitch beta (rad) is added;
  // without, it is left out (no fresh IMU: the tree's root is unknown). Returns how many
  // transforms out holds. Reuses out's storage: no allocation while the set of transforms is the
  // same as the last call's.
  std::size_t fill_dynamic(const JointVector& q, bool attitude_valid, double gamma, double beta,
                           const builtin_interfaces::msg::Time& stamp, tf2_msgs::msg::TFMessage& out) const;

  const std::string& prefix() const { return prefix_; }
  std::string frame(const std::string& link) const { return prefix_ + link; }

 private:
  std::vector<interop::TreeJoint> tree_;  // frame names already prefixed
  std::string prefix_;
  std::string G_, base_;
};

// The frame prefix of a namespace: "hexapod" -> "hexapod/", "" -> "".
std::string frame_prefix_for(const std::string& ros_namespace);

// Feet of the supporting set in {G} (m): their mean height is where the support polygon lies.
// NaN when no leg supports or q is not finite.
double support_height(const RobotModel& model, const JointVector& q, double gamma, double beta, std::uint8_t supporting_legs);

// The stability picture in frame `frame` ({G}): support polygon (closed LINE_STRIP, green while
// statically stable, red otherwise), projected COG (orange sphere), ideal COG (centroid, blue
// sphere), the error e between them (arrow), and the margin as text in mm. Drawn at height
// ground_z (m, in {G}; the support polygon's plane); a NaN ground_z draws at 0. Relaxed (no
// support): only the text, saying so.
void fill_stability_markers(const hexapod_msgs::msg::StabilityState& s, const std::string& frame, double ground_z,
                            visualization_msgs::msg::MarkerArray& out);

}  // namespace hexapod::service
