// hexapod_state_publisher: the robot describes itself to RViz, Foxglove and tf2 on any machine of
// the domain, with no ROS 2 node running (docs/interop.md). It publishes
//   /NS/robot_description   the URDF of the robot description (once; transient local)
//   /tf_static              the fixed joints (once; transient local)
//   /tf                     every revolute joint from each joint state, and G -> base_link from the
//                           IMU when the IMU's sample is within 3.5 periods of the joint state's
//   /NS/stability_markers   the support polygon, projected and ideal COG, e and the margin
// with frame names prefixed by --frame-prefix (default "NS/"), so two robots' trees never collide.
// It only reads the robot's state: it commands nothing.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hexapod/core/model.hpp"
#include "hexapod/service/options.hpp"

namespace hexapod::service {

struct StatePublisherOptions {
  CommonOptions common;
  std::optional<std::string> frame_prefix;  // unset: frame_prefix_for(namespace)
  std::string robot_name = "hexapod";       // <robot name> of the URDF
};

class StatePublisher {
 public:
  StatePublisher(StatePublisherOptions options, const RobotModel& model);
  ~StatePublisher();
  int run();   // until stop() or --duration; returns the exit code
  void stop(); // thread-safe: run() returns within one period

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::service
