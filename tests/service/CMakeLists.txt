# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
# The services' policy pieces in-process (no DDS traffic): the gateway's cycle (GatewayCore) over a
# fault-injecting hardware double, command writers, gait command decoding, diagnostics names, the
# monitor's view of the shared /diagnostics.
add_executable(test_service test_policy.cpp test_gateway_core.cpp test_control_policy.cpp test_tf_tree.cpp)
target_link_libraries(test_service PRIVATE hexapod_service GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_service DISCOVERY_TIMEOUT 30 PROPERTIES LABELS service)
