# Pure tests, no processes, devices or DDS: ctest -L unit. The services' policy: the gateway's cycle
# (GatewayCore) over a fault-injecting hardware double, its GaitState reading and its status level,
# the control's supervisor (leases, cmd_vel, fault latch, repeated stamps, verdicts) and its
# sensor watchdog and its check for a second gateway (sensor writers).
set_property(DIRECTORY PROPERTY LABELS unit)
add_executable(test_supervisor test_gateway_core.cpp test_planned_sit.cpp test_sensor_watch.cpp test_sensor_writers.cpp test_control_supervisor.cpp)
target_link_libraries(test_supervisor PRIVATE hexapod_supervisor GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_supervisor DISCOVERY_TIMEOUT 30 PROPERTIES LABELS supervisor)
