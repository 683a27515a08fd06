# Interoperability: URDF, a second DDS vendor (Cyclone) against the real services, the ROS 2
# interface package, several robots on one domain, and monitoring across network namespaces.

# --- URDF -------------------------------------------------------------------------------------------
find_package(urdfdom REQUIRED)
add_executable(test_urdf test_urdf.cpp)
target_link_libraries(test_urdf PRIVATE hexapod_urdf_gen urdfdom::urdfdom_model GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_urdf PROPERTIES LABELS interop)

# check_urdf (liburdfdom-tools) on what hexapod_urdf writes.
find_program(HEXAPOD_CHECK_URDF check_urdf REQUIRED)
add_test(NAME urdf_passes_check_urdf
  COMMAND sh -c "\"$1\" --robot \"$2\" --out \"$3\" && \"$4\" \"$3\"" sh
          "$<TARGET_FILE:hexapod_urdf>" "${HEXAPOD_CONFIG_DIR}/robot.yaml"
          "${CMAKE_CURRENT_BINARY_DIR}/hexapod.urdf" "${HEXAPOD_CHECK_URDF}")
set_tests_properties(urdf_passes_check_urdf PROPERTIES LABELS interop
  PASS_REGULAR_EXPRESSION "Successfully Parsed XML" FAIL_REGULAR_EXPRESSION "Error|error")
add_test(NAME urdf_rejects_a_missing_robot_file
  COMMAND "$<TARGET_FILE:hexapod_urdf>" --robot /nonexistent/robot.yaml --out -)
set_tests_properties(urdf_rejects_a_missing_robot_file PROPERTIES LABELS interop
  PASS_REGULAR_EXPRESSION "hexapod_urdf: .*/nonexistent/robot.yaml")

# --- The real services as processes (Cyclone client, several robots, network namespaces) ----------
find_program(HEXAPOD_IP ip PATHS /usr/sbin /sbin REQUIRED)
function(hexapod_interop_process_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hexapod_dds hexapod_core GTest::gtest_main hexapod_test_support hexapod_warnings)
  target_compile_definitions(${name} PRIVATE
    HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>"
    HEXAPOD_CYCLONE_CLIENT="$<TARGET_FILE:hexapod_cyclone_client>"
    HEXAPOD_CYCLONE_VIZ="$<TARGET_FILE:hexapod_cyclone_viz>"
    HEXAPOD_IP="${HEXAPOD_IP}")
  add_dependencies(${name} hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor hexapod_state_publisher
                   hexapod_cyclone_client hexapod_cyclone_viz)
endfunction()

hexapod_interop_process_test(test_cyclone test_cyclone.cpp)
gtest_discover_tests(test_cyclone PROPERTIES TIMEOUT 120 LABELS interop)
hexapod_interop_process_test(test_state_publisher test_state_publisher.cpp)
gtest_discover_tests(test_state_publisher PROPERTIES TIMEOUT 150 LABELS interop)

# --- ROS 2 interface package: references idl/ (no copies) and parses with Debian's rosidl -----------
find_program(HEXAPOD_ROSIDL rosidl REQUIRED)
# rosidl's own interpreter has rosidl_parser and catkin_pkg; a python3 earlier on PATH may not.
file(STRINGS "${HEXAPOD_ROSIDL}" rosidl_shebang LIMIT_COUNT 1)
string(REGEX REPLACE "^#![ \t]*([^ \t]+).*" "\\1" HEXAPOD_ROSIDL_PYTHON "${rosidl_shebang}")
add_test(NAME ros2_hexapod_msgs_package
  COMMAND "${HEXAPOD_ROSIDL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_ros2_package.py"
          "${PROJECT_SOURCE_DIR}/ros2/hexapod_msgs" "${PROJECT_SOURCE_DIR}/idl")
set_tests_properties(ros2_hexapod_msgs_package PROPERTIES LABELS interop PASS_REGULAR_EXPRESSION "PASS ros2/hexapod_msgs: ")

find_package(nlohmann_json REQUIRED)
hexapod_interop_process_test(test_multi_robot test_multi_robot.cpp)
target_link_libraries(test_multi_robot PRIVATE nlohmann_json::nlohmann_json)
gtest_discover_tests(test_multi_robot PROPERTIES TIMEOUT 120 LABELS interop)
hexapod_interop_process_test(test_many_participants test_many_participants.cpp)
gtest_discover_tests(test_many_participants PROPERTIES TIMEOUT 60 LABELS interop)

# Two network namespaces and a veth pair, made by the test (needs root, as in CI).
# The server binary itself, not the `fastdds discovery` wrapper: the test's kill must reach the
# server, and killing the Python wrapper left its child running (fastdds-tools).
find_program(HEXAPOD_FAST_DISCOVERY_SERVER fast-discovery-server REQUIRED)
hexapod_interop_process_test(test_network test_network.cpp)
target_link_libraries(test_network PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_network PRIVATE HEXAPOD_FAST_DISCOVERY_SERVER="${HEXAPOD_FAST_DISCOVERY_SERVER}")
# RUN_SERIAL: the namespaces isolate addresses and ports, but a robot, a discovery server and the
# remote tools at once keep their timing on a loaded 2-core machine only when run alone.
gtest_discover_tests(test_network PROPERTIES TIMEOUT 150 LABELS interop RUN_SERIAL TRUE)

# Reliability: 10 % packet loss, then an outage, between the gateway's and the control
# service's namespaces. The loss is an nftables rule (this kernel has no sch_netem).
find_program(HEXAPOD_NFT nft PATHS /usr/sbin /sbin REQUIRED)
add_executable(test_lossy_network test_lossy_network.cpp)
target_link_libraries(test_lossy_network PRIVATE hexapod_dds hexapod_core nlohmann_json::nlohmann_json GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_lossy_network PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>" HEXAPOD_IP="${HEXAPOD_IP}" HEXAPOD_NFT="${HEXAPOD_NFT}")
add_dependencies(test_lossy_network hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor)
# RUN_SERIAL: its rates and deadlines are the measurement; a parallel job would skew them.
gtest_discover_tests(test_lossy_network PROPERTIES TIMEOUT 180 LABELS reliability RUN_SERIAL TRUE)

# One controller per robot: a second joint-command writer holds the gateway.
hexapod_interop_process_test(test_one_controller test_one_controller.cpp)
gtest_discover_tests(test_one_controller PROPERTIES TIMEOUT 120 LABELS interop)

# Walk leases: a WALK stops by itself unless renewed.
hexapod_interop_process_test(test_walk_lease test_walk_lease.cpp)
gtest_discover_tests(test_walk_lease PROPERTIES TIMEOUT 120 LABELS interop)
