# Reliability under load: command storm, soak, lossless recorder. Real processes; run
# alone (RUN_SERIAL) so the deadline figures are the services' own, not other tests' load.
find_package(nlohmann_json REQUIRED)
add_executable(hexapod_storm storm_main.cpp)
target_link_libraries(hexapod_storm PRIVATE hexapod_service hexapod_warnings)

add_executable(test_reliability test_reliability.cpp)
target_include_directories(test_reliability PRIVATE ../system)
target_link_libraries(test_reliability PRIVATE hexapod_dds hexapod_core nlohmann_json::nlohmann_json GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_reliability PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>"
  HEXAPOD_STORM="$<TARGET_FILE:hexapod_storm>"
  HEXAPOD_STALL_PROBE="$<TARGET_FILE:hexapod_stall_probe>"
  HEXAPOD_ATTRIBUTE_MISSES="${PROJECT_SOURCE_DIR}/bench/dds/attribute_misses.py")
add_dependencies(test_reliability hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor hexapod_storm hexapod_stall_probe)
gtest_discover_tests(test_reliability PROPERTIES TIMEOUT 300 LABELS reliability RUN_SERIAL TRUE)
