<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexapod_viz</name>
  <version>0.1.0</version>
  <description>
    RViz 2 view of the hexapod-dds robot: robot model from /NS/robot_description, TF, and the
    stability markers (support polygon, projected and ideal COG, margin) in frame NS/G.
  </description>
  <maintainer email="hexapod-dds@example.org">hexapod-dds</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>

  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>rviz2</exec_depend>
  <exec_depend>rviz_default_plugins</exec_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
