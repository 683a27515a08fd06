# Whole-system tests: the real executables as separate processes over Fast DDS.
find_package(nlohmann_json REQUIRED)
add_executable(test_system test_loop.cpp test_lockstep.cpp test_sigterm.cpp test_control_restart.cpp test_omni_walk.cpp
  test_malformed.cpp test_writers.cpp test_bounded_hold.cpp)
target_link_libraries(test_system PRIVATE hexapod_dds hexapod_core nlohmann_json::nlohmann_json GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_system PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>" HEXAPOD_RAW_WRITER="$<TARGET_FILE:hexapod_raw_writer>")
add_dependencies(test_system hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor hexapod_experiment
  hexapod_record hexapod_state_publisher hexapod_raw_writer)
# RUN_SERIAL: these tests assert deadline budgets (fault within 120 ms of a kill, hold before the
# safe state); another process test on the same 2 cores adds its own load to what they measure.
gtest_discover_tests(test_system PROPERTIES TIMEOUT 120 LABELS system RUN_SERIAL TRUE)

# Reliability: 20 kill -9s of gateway or control at random moments of a walk.
add_executable(test_kill_storm test_kill_storm.cpp)
target_link_libraries(test_kill_storm PRIVATE hexapod_dds hexapod_core GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_kill_storm PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>")
add_dependencies(test_kill_storm hexapod_gateway hexapod_control)
# RUN_SERIAL: per-round budgets (see test_system); 300 s: the shared-memory storm may restart both
# services in some rounds (15 s recovery limit each).
gtest_discover_tests(test_kill_storm PROPERTIES TIMEOUT 300 LABELS reliability RUN_SERIAL TRUE)
