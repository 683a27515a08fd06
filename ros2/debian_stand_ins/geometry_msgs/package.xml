<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>geometry_msgs</name>
  <version>0.0.0</version>
  <description>
    CI/Debian-only stand-in for ROS 2's geometry_msgs: Point, Point32, Polygon from the project's idl/geometry_msgs.
    Never built on a ROS 2 machine, whose distro package it would shadow.
  </description>
  <maintainer email="hexapod-dds@example.org">hexapod-dds</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_generator_c</buildtool_depend>
  <buildtool_depend>rosidl_generator_cpp</buildtool_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
