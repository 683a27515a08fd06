# RViz config and launch file for a ROS 2 machine watching the robot (docs/interop.md). Nothing to
# compile: the robot publishes its own URDF, TF and stability markers.
cmake_minimum_required(VERSION 3.8)
project(hexapod_viz NONE)

find_package(ament_cmake REQUIRED)
install(DIRECTORY launch rviz DESTINATION share/${PROJECT_NAME})
ament_package()
