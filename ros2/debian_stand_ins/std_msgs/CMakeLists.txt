# CI/Debian-only stand-in for ROS 2's std_msgs (README.md): the types of idl/std_msgs that
# hexapod_msgs needs, generated in place from idl/ like hexapod_msgs itself.
cmake_minimum_required(VERSION 3.8)
project(std_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators QUIET)
# A ROS 2 distro: its own std_msgs must not be shadowed.
if(rosidl_default_generators_FOUND)
  message(FATAL_ERROR "std_msgs: Debian CI stand-in, not for a ROS 2 machine. "
    "Build only ros2/hexapod_msgs and ros2/hexapod_viz there (docs/interop.md).")
endif()
find_package(rosidl_cmake REQUIRED)
find_package(rosidl_generator_c REQUIRED)
find_package(rosidl_generator_cpp REQUIRED)
find_package(builtin_interfaces REQUIRED)

set(HEXAPOD_IDL_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../../idl" CACHE PATH "The project's idl/ directory")
get_filename_component(idl_dir "${HEXAPOD_IDL_DIR}/std_msgs" ABSOLUTE)
rosidl_generate_interfaces(${PROJECT_NAME}
  "${idl_dir}:msg/Header.idl"
  DEPENDENCIES builtin_interfaces)
ament_package()
