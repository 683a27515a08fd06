# The gateway's stop when the control service dies mid-step, on the MuJoCo robot (docs/reliability.md).
find_package(CLI11 REQUIRED)
add_executable(hexapod_safe_stop_matrix safe_stop_matrix.cpp)
target_link_libraries(hexapod_safe_stop_matrix PRIVATE hexapod_dds hexapod_core hexapod_proc CLI11::CLI11 hexapod_warnings)
target_compile_definitions(hexapod_safe_stop_matrix PRIVATE
  HEXAPOD_DEFAULT_QOS_FILE="${HEXAPOD_QOS_DIR}/hexapod_qos.xml"
  HEXAPOD_DEFAULT_ROBOT_FILE="${HEXAPOD_CONFIG_DIR}/robot.yaml"
  HEXAPOD_APPS_DIR="${CMAKE_BINARY_DIR}/src/apps")
