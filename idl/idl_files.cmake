# Every type the topics carry, with the types they include: the one list that fastddsgen
# (src/msgs) and Cyclone's idlc (src/interop) both generate from.
set(HEXAPOD_IDL_FILES
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Point32.idl
  geometry_msgs/msg/Polygon.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Vector3.idl
  sensor_msgs/msg/JointState.idl
  sensor_msgs/msg/Imu.idl
  diagnostic_msgs/msg/KeyValue.idl
  diagnostic_msgs/msg/DiagnosticStatus.idl
  diagnostic_msgs/msg/DiagnosticArray.idl
  hexapod_msgs/msg/JointCommand.idl
  hexapod_msgs/msg/StabilityState.idl
  hexapod_msgs/msg/GaitCommand.idl
  hexapod_msgs/msg/GaitState.idl
  hexapod_msgs/msg/SimTruth.idl)
