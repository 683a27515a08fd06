# The ROS 2 packages of ros2/ built with Debian 12's colcon and rosidl (C and C++ generators)
# against the CI stand-ins, then checked: scripts/ros2-colcon-build.sh. Needs no project target.
find_program(HEXAPOD_COLCON colcon REQUIRED)
add_test(NAME ros2_hexapod_msgs_builds_with_colcon
  COMMAND "${PROJECT_SOURCE_DIR}/scripts/ros2-colcon-build.sh" "${CMAKE_CURRENT_BINARY_DIR}/colcon_ws")
# 20 to 40 s on 2 cores (six small packages), depending on the load.
set_tests_properties(ros2_hexapod_msgs_builds_with_colcon PROPERTIES LABELS ros2 TIMEOUT 300)
