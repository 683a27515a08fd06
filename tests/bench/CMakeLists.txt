# The benchmarks' own tools (label bench): the stall probe, the attribution of misses to stalls,
# and the stall benchmark end to end on a short run (docs/stalls.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Bench.AttributeMisses COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_attribute_misses.py")
add_test(NAME Bench.StallProbe COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_stall_probe.py" $<TARGET_FILE:hexapod_stall_probe>)
# 3 s at 500 Hz, two monitors, the probe beside it: every file written and every event classified.
add_test(NAME Bench.StallBenchEndToEnd COMMAND "${PROJECT_SOURCE_DIR}/bench/dds/run_stall_bench.sh" "${PROJECT_BINARY_DIR}" 3 500 default)
set_tests_properties(Bench.StallBenchEndToEnd PROPERTIES ENVIRONMENT HEXAPOD_SKIP_CALIBRATION=1
  PASS_REGULAR_EXPRESSION "\\| 500 Hz \\| default \\|.*raw results in" TIMEOUT 120)
set_tests_properties(Bench.AttributeMisses Bench.StallProbe Bench.StallBenchEndToEnd PROPERTIES LABELS bench)
