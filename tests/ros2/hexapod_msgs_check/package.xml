<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_msgs_check</name>
  <version>0.0.0</version>
  <description>CI only: builds against the installed hexapod_msgs and prints messages it fills.</description>
  <maintainer email="hexapod-dds@example.org">hexapod-dds</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <depend>hexapod_msgs</depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
