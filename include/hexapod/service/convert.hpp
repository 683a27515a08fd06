// Between the core's plain structs and the ROS 2 messages on the wire. Decoders validate: a
// message that does not fit the robot description is refused with a reason, never applied.
#pragma once

#include <string>
#include <vector>

#include "builtin_interfaces/msg/Time.h"
#include "diagnostic_msgs/msg/DiagnosticArray.h"
#include "hexapod/core/control_core.hpp"
#include "hexapod/hw/hardware.hpp"
#include "hexapod/supervisor/control_supervisor.hpp"
#include "hexapod_msgs/msg/GaitCommand.h"
#include "hexapod_msgs/msg/GaitState.h"
#include "hexapod_msgs/msg/JointCommand.h"
#include "hexapod_msgs/msg/StabilityState.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/JointState.h"

namespace hexapod::service {

// Sizes the message for the model once (names set, arrays of 18) so per-tick fills allocate nothing.
void init_joint_state(const RobotModel& model, sensor_msgs::msg::JointState& msg);
void fill_joint_state(const hw::RobotState& s, const builtin_interfaces::msg::Time& stamp, sensor_msgs::msg::JointState& msg);
void fill_imu(const hw::ImuSample& imu, const builtin_interfaces::msg::Time& stamp, sensor_msgs::msg::Imu& msg);

// Empty string when valid; otherwise why not (names must be empty or the model's, in order).
std::string decode_joint_state(const sensor_msgs::msg::JointState& msg, const RobotModel& model, JointVector& q);
std::string decode_joint_command(const hexapod_msgs::msg::JointCommand& msg, const RobotModel& model, JointVector& q);
// gamma (roll about X) and beta (pitch about Y) of Eq. 7 from the orientation quaternion.
std::string decode_imu(const sensor_msgs::msg::Imu& msg, double& gamma, double& beta);

void fill_stability(const Stability& s, const builtin_interfaces::msg::Time& stamp, hexapod_msgs::msg::StabilityState& msg);

using supervisor::GaitRequest;  // and the lease constants (supervisor/control_supervisor.hpp)
using supervisor::kCmdVelTimeout;
using supervisor::kDefaultWalkLease;
using supervisor::kMaxWalkLease;
// Empty string when the command's enums and numbers are valid (the gait checks the workspace).
std::string decode_gait_command(const hexapod_msgs::msg::GaitCommand& msg, GaitRequest& out, Refusal* kind = nullptr);

// Names on the shared /diagnostics follow the ROS convention "node: item" with the node's fully
// qualified name (no leading '/'), so that robots on one domain never share a status name:
// diagnostic_node("r1", "gateway") is "r1/gateway"; its items are "r1/gateway: bus".
std::string diagnostic_node(const std::string& ros_namespace, const std::string& node);

// The statuses of node `node` (diagnostic_node()): an item named like the node's own short name
// (the last token of `node`) is the node's own status, named `node`; any other item is named
// "node: item". hardware_id gets the robot's namespace: "r1: /dev/ttyUSB0".
void to_diagnostics(const std::vector<hw::DiagStatus>& in, const std::string& node, const builtin_interfaces::msg::Time& stamp,
                    diagnostic_msgs::msg::DiagnosticArray& out);

}  // namespace hexapod::service
