# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
find_package(orocos_kdl REQUIRED)
add_executable(test_core
  test_model.cpp
  test_kinematics.cpp
  test_stability.cpp
  test_gait.cpp test_gait_twist.cpp test_gait_periodic.cpp
  test_posture.cpp
  test_control_core.cpp
  test_settle.cpp
  test_percentile.cpp
)
target_include_directories(test_core PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(test_core PRIVATE hexapod_core hexapod_fuzzy ${orocos_kdl_LIBRARIES} GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 30 PROPERTIES LABELS core)
