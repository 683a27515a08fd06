# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
# IDL against ROS 2 (rosidl), and the generated types through their PubSubTypes.
find_program(HEXAPOD_ROSIDL rosidl REQUIRED)
# The Python that runs rosidl has rosidl_parser; a python3 earlier on PATH may not.
file(STRINGS "${HEXAPOD_ROSIDL}" rosidl_shebang LIMIT_COUNT 1)
string(REGEX REPLACE "^#![ \t]*([^ \t]+).*" "\\1" HEXAPOD_ROSIDL_PYTHON "${rosidl_shebang}")

add_test(NAME idl_matches_ros2
  COMMAND "${HEXAPOD_ROSIDL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_idl.py" "${HEXAPOD_ROSIDL}"
          "${CMAKE_CURRENT_SOURCE_DIR}/msg" "${PROJECT_SOURCE_DIR}/idl")
# The checker itself catches a swapped field and a missing default (deliberately wrong IDL in bad/).
add_test(NAME idl_check_rejects_swapped_fields
  COMMAND "${HEXAPOD_ROSIDL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_idl.py" "${HEXAPOD_ROSIDL}"
          "${CMAKE_CURRENT_SOURCE_DIR}/msg" "${CMAKE_CURRENT_SOURCE_DIR}/bad" geometry_msgs/msg/Point)
set_tests_properties(idl_check_rejects_swapped_fields PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL geometry_msgs/msg/Point.idl: differs")
add_test(NAME idl_check_rejects_missing_default
  COMMAND "${HEXAPOD_ROSIDL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/check_idl.py" "${HEXAPOD_ROSIDL}"
          "${CMAKE_CURRENT_SOURCE_DIR}/msg" "${CMAKE_CURRENT_SOURCE_DIR}/bad" geometry_msgs/msg/Quaternion)
set_tests_properties(idl_check_rejects_missing_default PROPERTIES
  PASS_REGULAR_EXPRESSION "FAIL geometry_msgs/msg/Quaternion.idl: differs")

add_executable(test_msgs test_msgs.cpp)
target_link_libraries(test_msgs PRIVATE hexapod_dds GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_msgs PROPERTIES LABELS idl)
