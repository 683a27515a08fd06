# Needs "dynamixel" in the area list of bench/CMakeLists.txt.
add_executable(bench_dynamixel bench_dynamixel.cpp)
target_link_libraries(bench_dynamixel PRIVATE hexapod_dynamixel hexapod_test_support benchmark::benchmark hexapod_warnings)
target_compile_definitions(bench_dynamixel PRIVATE
  HEXAPOD_CONFIG_DIR="${HEXAPOD_CONFIG_DIR}"
  HEXAPOD_SERVO_EMULATOR="$<TARGET_FILE:hexapod_servo_emulator>")
add_dependencies(bench_dynamixel hexapod_servo_emulator)
