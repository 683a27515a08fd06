# hexapod_record and hexapod_replay against the real gateway, control and monitor processes.
find_package(nlohmann_json REQUIRED)
add_executable(test_record test_record.cpp)
target_include_directories(test_record PRIVATE ../system)
target_link_libraries(test_record PRIVATE hexapod_dds hexapod_mcap nlohmann_json::nlohmann_json GTest::gtest_main
  hexapod_test_support hexapod_warnings)
# The independent reader of tests/mcap/js (node; its packages installed by npm ci into the build tree).
find_program(HEXAPOD_NODE node REQUIRED)
target_compile_definitions(test_record PRIVATE HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>"
  HEXAPOD_NODE="${HEXAPOD_NODE}" HEXAPOD_MCAP_JS_DIR="${PROJECT_SOURCE_DIR}/tests/mcap/js"
  HEXAPOD_NPM_DIR="${CMAKE_CURRENT_BINARY_DIR}/js")
add_dependencies(test_record hexapod_gateway hexapod_control hexapod_monitor hexapod_record hexapod_replay)
gtest_discover_tests(test_record PROPERTIES TIMEOUT 300 LABELS record)
