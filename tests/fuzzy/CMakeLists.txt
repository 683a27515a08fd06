# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
add_executable(test_fuzzy
  test_against_fuzzylite.cpp
  test_gain_shape.cpp
  test_errors.cpp
  test_allocations.cpp
)
# fuzzylite directly too: it is the reference engine of the cross-check.
target_link_libraries(test_fuzzy PRIVATE hexapod_fuzzy PkgConfig::FUZZYLITE GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_fuzzy DISCOVERY_TIMEOUT 30 PROPERTIES LABELS fuzzy)
