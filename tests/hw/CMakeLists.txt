# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
add_executable(test_hw test_safety.cpp test_loopback.cpp)
target_link_libraries(test_hw PRIVATE hexapod_hw GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_hw DISCOVERY_TIMEOUT 30 PROPERTIES LABELS hw)
