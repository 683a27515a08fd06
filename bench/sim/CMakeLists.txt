# Physics steps per second and real-time factor of the simulated robot (1 ms steps).
add_executable(hexapod_sim_bench bench_sim.cpp)
target_include_directories(hexapod_sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
target_link_libraries(hexapod_sim_bench PRIVATE hexapod_sim hexapod_test_support benchmark::benchmark hexapod_warnings)
