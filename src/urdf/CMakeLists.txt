# The URDF of the robot description (for urdfdom, RViz and the ROS 2 side).
find_package(CLI11 REQUIRED)
hexapod_library(hexapod_urdf_gen AREA urdf SOURCES tree.cpp urdf.cpp PUBLIC hexapod_core)
hexapod_executable(hexapod_urdf SOURCES urdf_main.cpp LIBS hexapod_urdf_gen CLI11::CLI11)
