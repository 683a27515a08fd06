# libFuzzer targets for the parsers that eat bytes from the outside world, linked against the
# project's own libraries (hexapod_protocol, hexapod_emulator, hexapod_dynamixel, hexapod_dds), which the fuzzing build compiles
# instrumented. Built by the main project with -DHEXAPOD_FUZZERS=ON and clang (scripts/run-fuzzers.sh).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEXAPOD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
foreach(target status_parser wit_parser)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE hexapod_protocol hexapod_emulator)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
endforeach()
target_link_libraries(fuzz_wit_parser PRIVATE hexapod_dynamixel)  # the IMU tracker the frames feed
# Every topic type's deserialize, as the services' readers call it (hexapod/dds/checked_type.hpp).
add_executable(fuzz_cdr_types fuzz_cdr_types.cpp)
target_link_libraries(fuzz_cdr_types PRIVATE hexapod_dds)
target_link_options(fuzz_cdr_types PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_cdr_types PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
