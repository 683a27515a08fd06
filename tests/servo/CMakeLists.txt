# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
add_executable(hexapod_servo_tests test_position_loop.cpp test_config.cpp test_units.cpp)
target_link_libraries(hexapod_servo_tests PRIVATE hexapod_servo GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(hexapod_servo_tests PROPERTIES LABELS servo TIMEOUT 30)
