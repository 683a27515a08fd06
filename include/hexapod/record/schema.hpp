// A topic type's MCAP schema in the ros2idl encoding (the MCAP well-known schema registry): the
// type's own IDL file followed by each IDL file it includes, transitively, every one after a line
// of 80 '=' and "IDL: pkg/msg/Type". The project's idl/ is the one definition of every type, so
// the recording carries exactly what the robot's and the Cyclone client's code were built from.
#pragma once

#include <string>

namespace hexapod::record {

// type: "sensor_msgs/msg/JointState"; idl_dir: the folder holding sensor_msgs/msg/JointState.idl.
// Throws std::runtime_error naming the file that is missing or unreadable.
std::string ros2idl_schema(const std::string& idl_dir, const std::string& type);

}  // namespace hexapod::record
