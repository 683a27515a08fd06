set_property(DIRECTORY PROPERTY LABELS dynamixel)
add_executable(hexapod_dynamixel_tests
  test_protocol.cpp
  test_packet_parser.cpp
  test_wit.cpp
  test_servo_bus_emulator.cpp
  test_serial_port.cpp
  test_backend.cpp
  test_emulators.cpp
  test_no_alloc.cpp
)
target_link_libraries(hexapod_dynamixel_tests PRIVATE
  hexapod_dynamixel hexapod_emulator GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(hexapod_dynamixel_tests PRIVATE
  HEXAPOD_SERVO_EMULATOR="$<TARGET_FILE:hexapod_servo_emulator>"
  HEXAPOD_IMU_EMULATOR="$<TARGET_FILE:hexapod_imu_emulator>")
add_dependencies(hexapod_dynamixel_tests hexapod_servo_emulator hexapod_imu_emulator)
gtest_discover_tests(hexapod_dynamixel_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS dynamixel)

# The real robot's stack on emulated devices: emulators on ptys, hexapod_gateway --backend
# dynamixel, hexapod_control and hexapod_cmd as processes over Fast DDS; what the gateway says when
# it runs without --secure (test_dynamixel_security.cpp); start-up, relax and validity policy
# (test_dynamixel_safety.cpp).
add_executable(test_dynamixel_system test_dynamixel_system.cpp test_dynamixel_security.cpp test_dynamixel_safety.cpp)
target_link_libraries(test_dynamixel_system PRIVATE hexapod_dds hexapod_core GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_dynamixel_system PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>"
  HEXAPOD_SERVO_EMULATOR="$<TARGET_FILE:hexapod_servo_emulator>"
  HEXAPOD_IMU_EMULATOR="$<TARGET_FILE:hexapod_imu_emulator>"
  HEXAPOD_MAKE_CERTS="${PROJECT_SOURCE_DIR}/scripts/make-certs.sh")
add_dependencies(test_dynamixel_system
  hexapod_servo_emulator hexapod_imu_emulator hexapod_gateway hexapod_control hexapod_cmd)
gtest_discover_tests(test_dynamixel_system DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS system)

# The libFuzzer targets (fuzz/, clang-14, ASan + UBSan) for a bounded time from the seed corpus,
# built by scripts/run-fuzzers.sh in a directory of their own; a crash fails the test.
add_test(NAME fuzz_parsers
  COMMAND ${CMAKE_COMMAND} -E env FUZZ_SECONDS=15 BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
          ${CMAKE_SOURCE_DIR}/scripts/run-fuzzers.sh)
# RUN_SERIAL: the sanitized fuzzers take a whole core, which the process tests need for their deadlines.
set_tests_properties(fuzz_parsers PROPERTIES LABELS fuzz TIMEOUT 400 RUN_SERIAL TRUE)
