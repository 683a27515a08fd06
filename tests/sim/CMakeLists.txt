# Pure tests, no processes or devices: ctest -L unit.
set_property(DIRECTORY PROPERTY LABELS unit)
find_package(PNG REQUIRED)  # the render test reads its PNG back

add_executable(hexapod_sim_tests
  test_mjcf.cpp
  test_servo.cpp
  test_standing.cpp
  test_backend.cpp
  test_render.cpp
  test_walk.cpp
  test_no_alloc.cpp
  test_world_draw.cpp
)
target_link_libraries(hexapod_sim_tests PRIVATE hexapod_sim GTest::gtest_main hexapod_test_support PNG::PNG hexapod_warnings)
gtest_discover_tests(hexapod_sim_tests PROPERTIES LABELS sim TIMEOUT 120)
