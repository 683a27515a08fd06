add_executable(bench_control_tick bench_control_tick.cpp)
# hexapod_service for the fuzzy schedule behind the core's GainSchedule (as the control service).
target_link_libraries(bench_control_tick PRIVATE hexapod_core hexapod_service hexapod_test_support benchmark::benchmark hexapod_warnings)
