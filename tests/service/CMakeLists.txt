# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
# The services' DDS-side pieces in-process (no DDS traffic): command writers, message decoding and
# the refusal kinds, diagnostics names, the monitor's view of the shared /diagnostics, the rate
# loop, the TF tree. The policy itself is tested in tests/supervisor.
add_executable(test_service test_writers_and_convert.cpp test_decode_and_rates.cpp test_tf_tree.cpp)
target_link_libraries(test_service PRIVATE hexapod_service GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_service DISCOVERY_TIMEOUT 30 PROPERTIES LABELS service)
