// Names of the profiles in qos/hexapod_qos.xml, and the loop period their deadlines derive from.
// The XML file documents each choice; docs/topics-and-qos.md has the topic -> profile table.
#pragma once

#include <chrono>
#include <string_view>

namespace hexapod::dds {

// Default loop period T (50 Hz), chosen from the RX bus budget (see qos/hexapod_qos.xml).
// Writers offer a 2 T deadline, readers request 3 T; --deadline-scale multiplies both.
inline constexpr std::chrono::milliseconds kDefaultLoopPeriod{20};

struct EndpointProfile {
  std::string_view writer;
  std::string_view reader;
};

namespace profiles {
inline constexpr std::string_view kParticipant = "hexapod_participant";  // UDPv4 (SHM: hexapod_participant_shm)
inline constexpr std::string_view kParticipantLoopback = "hexapod_participant_loopback";  // UDP 127.0.0.1
// joint_states, imu: best effort, volatile, keep last 1, deadline.
inline constexpr EndpointProfile kSensorStream{"sensor_stream_writer", "sensor_stream_reader"};
// joint_commands: best effort, volatile, keep last 1, deadline watched by the gateway.
inline constexpr EndpointProfile kCommandStream{"command_stream_writer", "command_stream_reader"};
// gait_command: reliable, transient local, keep last 1 (late joiners get the last command); the
// reader keeps all (bounded), so every command that arrives is processed.
inline constexpr EndpointProfile kGaitCommand{"gait_command_writer", "gait_command_reader"};
// gait_command from a tool that must deliver every command of a burst: keep all, bounded.
inline constexpr std::string_view kGaitCommandQueueWriter = "gait_command_queue_writer";
// stability, gait_state: reliable, transient local, keep last 1.
inline constexpr EndpointProfile kState{"state_writer", "state_reader"};
// stability: as kState, the writer keeps 1 s of samples for repairs; the recorder's reader keeps all.
inline constexpr EndpointProfile kStability{"stability_writer", "stability_record_reader"};
// The MCAP recorder's reader of the best-effort streams: best effort, volatile, keep last 256, no
// deadline (it must not lose a sample between two listener calls; the reliable topics it reads
// with kStability.reader).
inline constexpr std::string_view kStreamRecordReader = "stream_record_reader";
// The recorder's reader of the reliable volatile topics (/tf, stability_markers): as
// kStability.reader, but volatile, since a transient-local reader matches no volatile writer.
inline constexpr std::string_view kVolatileRecordReader = "volatile_record_reader";
// /diagnostics: reliable, transient local, keep last 1.
inline constexpr EndpointProfile kDiagnostics{"diagnostics_writer", "diagnostics_reader"};
// robot_description and /tf_static: reliable, transient local, keep last 1, as ROS 2's
// robot_state_publisher and tf2's static broadcaster (a late RViz gets them at once).
inline constexpr std::string_view kLatchedWriter = "latched_writer";
// /tf: reliable, volatile, keep last 100 (tf2's dynamic broadcaster); never blocks: keep last.
inline constexpr std::string_view kTfWriter = "tf_writer";
// stability_markers: reliable, volatile, keep last 1 (RViz's Marker display default).
inline constexpr std::string_view kMarkersWriter = "markers_writer";
// cmd_vel: best effort, volatile, keep last 1, no deadline: matches any Twist publisher (teleop
// nodes and Nav2 publish reliable); only the newest velocity matters, its lease is the timeout.
inline constexpr std::string_view kCmdVelReader = "cmd_vel_reader";
}  // namespace profiles

}  // namespace hexapod::dds
