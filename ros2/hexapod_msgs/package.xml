<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_msgs</name>
  <version>0.6.1</version>
  <!-- 0.2.0: GaitCommand.lease_duration, SimTruth.com_position and true_margin_m (wire changes). -->
  <!-- 0.3.0: StabilityState.delta_theta_x/_y renamed theta_c_x/_y (what they carry; same layout on the wire). -->
  <!-- 0.5.0: GAIT_RIPPLE and GAIT_WAVE, GaitState.gait and PHASE_STEP_IN, PHASE_WALKING, PHASE_STEP_OUT,
       StabilityState.supporting_legs (wire change: ripple and wave gaits). -->
  <!-- 0.4.0: GaitCommand.motion, linear_x, linear_y, angular_z, gait (wire change: walking in any direction). -->
  <!-- 0.6.0: GaitCommand RENEW (4); lease_duration at most 5 s, 2 s by default (same layout); GatewayStatus (the gateway's fault contract). -->
  <!-- 0.6.1: GatewayStatus FAULT_PLANNED_SIT (4): a constant, same layout. -->
  <description>
    Message types of the hexapod-dds robot (joint commands, stability, gait command and state,
    simulation ground truth), built from the project's own idl/hexapod_msgs/msg/*.idl so that
    ROS 2 tools (ros2 topic echo, rqt, rosbag2) can read the robot's topics.
  </description>
  <maintainer email="hexapod-dds@example.org">hexapod-dds</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
