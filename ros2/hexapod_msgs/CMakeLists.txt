# ROS 2 interface package for the hexapod's own message types. It builds the project's IDL files
# in place (idl/hexapod_msgs/msg/*.idl, two directories up): there is one definition of each type,
# shared with the robot's fastddsgen build and the Cyclone client. Build it in a ROS 2 workspace
# (docs/interop.md): colcon finds this directory through a symlink or a copy of the
# whole checkout, and HEXAPOD_IDL_DIR points elsewhere if the package is moved.
cmake_minimum_required(VERSION 3.8)
project(hexapod_msgs)

find_package(ament_cmake REQUIRED)
# A ROS 2 distro has rosidl_default_generators (C, C++, Python, typesupports). Debian 12 has only
# the C and C++ generators: found directly, each registers itself as a rosidl_generate_interfaces
# extension. That is the CI build (scripts/ros2-colcon-build.sh); it gives headers and the C
# library, no typesupport, so nothing that can go on a wire.
find_package(rosidl_default_generators QUIET)
if(NOT rosidl_default_generators_FOUND)
  message(STATUS "hexapod_msgs: no rosidl_default_generators; C and C++ generators only")
  find_package(rosidl_cmake REQUIRED)
  find_package(rosidl_generator_c REQUIRED)
  find_package(rosidl_generator_cpp REQUIRED)
endif()
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

set(HEXAPOD_IDL_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../idl" CACHE PATH "The project's idl/ directory")
get_filename_component(idl_pkg_dir "${HEXAPOD_IDL_DIR}/hexapod_msgs" ABSOLUTE)
if(NOT EXISTS "${idl_pkg_dir}/msg/GaitCommand.idl")
  message(FATAL_ERROR "hexapod_msgs: ${idl_pkg_dir}/msg/GaitCommand.idl not found; set HEXAPOD_IDL_DIR to the project's idl/")
endif()

# "<base>:<relative>" tuples: rosidl takes interface files from outside the package this way.
rosidl_generate_interfaces(${PROJECT_NAME}
  "${idl_pkg_dir}:msg/JointCommand.idl"
  "${idl_pkg_dir}:msg/StabilityState.idl"
  "${idl_pkg_dir}:msg/GaitCommand.idl"
  "${idl_pkg_dir}:msg/GaitState.idl"
  "${idl_pkg_dir}:msg/SimTruth.idl"
  "${idl_pkg_dir}:msg/GatewayStatus.idl"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs)

if(rosidl_default_generators_FOUND)
  ament_export_dependencies(rosidl_default_runtime)
endif()  # else the generators export rosidl_runtime_c and _cpp themselves
ament_package()
