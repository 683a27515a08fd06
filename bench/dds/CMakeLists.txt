# DDS benchmarks. latency_stats.hpp is shared with the full-loop benchmark that sits beside this.
add_library(hexapod_bench_latency INTERFACE)
target_include_directories(hexapod_bench_latency INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(bench_dds_pingpong bench_dds_pingpong.cpp)
target_link_libraries(bench_dds_pingpong PRIVATE hexapod_dds hexapod_core hexapod_bench_latency hexapod_warnings)

# The machine's own stalls, beside the loop benchmark (docs/stalls.md).
add_executable(hexapod_stall_probe stall_probe.cpp)
target_link_libraries(hexapod_stall_probe PRIVATE hexapod_service hexapod_warnings)

# A newcomer's wait for a running robot's first sample (run_first_sample_bench.sh).
find_package(CLI11 REQUIRED)
add_executable(hexapod_first_sample first_sample.cpp)
target_link_libraries(hexapod_first_sample PRIVATE hexapod_dds CLI11::CLI11 hexapod_warnings)
