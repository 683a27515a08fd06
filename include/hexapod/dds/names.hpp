// ROS 2 names on DDS: topic /a/b is DDS topic rt/a/b. Relative names are resolved in the robot's
// namespace, absolute ones (leading '/') are not: ros_topic("hexapod", "joint_states") is
// "rt/hexapod/joint_states", ros_topic("hexapod", "/diagnostics") is "rt/diagnostics".
#pragma once

#include <string>
#include <string_view>

namespace hexapod::dds {

inline constexpr std::string_view kDefaultNamespace = "hexapod";

// Topic names of the project, relative to the robot namespace unless absolute.
namespace topics {
inline constexpr std::string_view kJointStates = "joint_states";      // sensor_msgs/JointState
inline constexpr std::string_view kImu = "imu";                       // sensor_msgs/Imu
inline constexpr std::string_view kJointCommands = "joint_commands";  // hexapod_msgs/JointCommand
inline constexpr std::string_view kStability = "stability";           // hexapod_msgs/StabilityState
inline constexpr std::string_view kGaitCommand = "gait_command";      // hexapod_msgs/GaitCommand
inline constexpr std::string_view kGaitState = "gait_state";          // hexapod_msgs/GaitState
inline constexpr std::string_view kSimTruth = "sim_truth";            // hexapod_msgs/SimTruth (sim only)
inline constexpr std::string_view kGatewayStatus = "gateway_status";  // hexapod_msgs/GatewayStatus (the fault contract)
inline constexpr std::string_view kDiagnostics = "/diagnostics";      // diagnostic_msgs/DiagnosticArray
inline constexpr std::string_view kCmdVel = "cmd_vel";                // geometry_msgs/Twist (teleop, Nav2)
// hexapod_state_publisher: what RViz and Foxglove read (tf2's topics are global; frames carry a prefix).
inline constexpr std::string_view kRobotDescription = "robot_description";  // std_msgs/String (URDF)
inline constexpr std::string_view kTf = "/tf";                              // tf2_msgs/TFMessage
inline constexpr std::string_view kTfStatic = "/tf_static";                 // tf2_msgs/TFMessage
inline constexpr std::string_view kStabilityMarkers = "stability_markers";  // visualization_msgs/MarkerArray
}  // namespace topics

// Fully qualified ROS name: "/" + namespace + "/" + name, or name itself when absolute.
// Throws DdsError when the namespace or name is not a valid ROS 2 name (tokens of [A-Za-z0-9_]
// not starting with a digit, separated by single '/', no trailing '/').
std::string resolve_ros_name(std::string_view ros_namespace, std::string_view name);

// DDS topic name of a ROS topic: "rt" + resolve_ros_name(ros_namespace, name).
std::string ros_topic(std::string_view ros_namespace, std::string_view name);

}  // namespace hexapod::dds
