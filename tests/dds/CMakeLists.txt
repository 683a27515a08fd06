# hexapod_dds: unit tests in one process, and real two-process exchanges with dds_test_peer.
add_executable(dds_test_peer dds_test_peer.cpp)
target_link_libraries(dds_test_peer PRIVATE hexapod_dds hexapod_warnings)

add_executable(test_dds test_dds_unit.cpp test_dds_exchange.cpp test_deadline_timing.cpp test_latency_stats.cpp
  test_checked_type.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(test_dds PRIVATE hexapod_dds nlohmann_json::nlohmann_json GTest::gtest_main hexapod_test_support hexapod_warnings)
target_include_directories(test_dds PRIVATE "${PROJECT_SOURCE_DIR}/bench/dds")
target_compile_definitions(test_dds PRIVATE DDS_TEST_PEER="$<TARGET_FILE:dds_test_peer>")
add_dependencies(test_dds dds_test_peer)
gtest_discover_tests(test_dds PROPERTIES TIMEOUT 60)

# DDS-Security (docs/security.md): the file checks in one process, then the secured services as
# processes against outsiders (unauthenticated Fast DDS, Cyclone DDS, another CA, the monitor
# identity, permissions the monitor signed itself). Certificates come from scripts/make-certs.sh,
# run by the test into a temp directory.
add_executable(test_security test_security_files.cpp test_security_system.cpp test_security_forgery.cpp)
target_link_libraries(test_security PRIVATE hexapod_dds hexapod_core GTest::gmock GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_security PRIVATE
  HEXAPOD_MAKE_CERTS="${PROJECT_SOURCE_DIR}/scripts/make-certs.sh"
  HEXAPOD_FORGE_PERMISSIONS="${PROJECT_SOURCE_DIR}/tests/dds/forge-permissions.sh"
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>"
  HEXAPOD_CYCLONE_CLIENT="$<TARGET_FILE:hexapod_cyclone_client>"
  HEXAPOD_CYCLONE_CONFIG="${PROJECT_SOURCE_DIR}/qos/cyclonedds_loopback.xml")
add_dependencies(test_security hexapod_gateway hexapod_control hexapod_cmd hexapod_monitor hexapod_cyclone_client)
gtest_discover_tests(test_security PROPERTIES TIMEOUT 120 LABELS security)

# Bad configuration end to end: hexapod_gateway and hexapod_control given broken files exit 2.
# (hexapod_test_support: the domain leases of process.hpp and HEXAPOD_DEFAULT_QOS_FILE.)
add_executable(test_bad_config test_bad_config.cpp)
target_link_libraries(test_bad_config PRIVATE hexapod_dds nlohmann_json::nlohmann_json GTest::gmock GTest::gtest_main hexapod_test_support hexapod_warnings)
target_compile_definitions(test_bad_config PRIVATE
  HEXAPOD_BIN_DIR="$<TARGET_FILE_DIR:hexapod_gateway>")
add_dependencies(test_bad_config hexapod_gateway hexapod_control)
gtest_discover_tests(test_bad_config PROPERTIES TIMEOUT 60 LABELS config)

# Start-up clean-up of the shared memory that killed participants leave.
add_executable(test_shm_clean test_shm_clean.cpp)
target_link_libraries(test_shm_clean PRIVATE hexapod_dds GTest::gtest_main hexapod_test_support hexapod_warnings)
gtest_discover_tests(test_shm_clean PROPERTIES TIMEOUT 30 LABELS reliability)

# An independent writer of raw payloads (its own TopicDataType, none of the project's types) for
# the malformed-sample tests (tests/system/test_malformed.cpp).
add_executable(hexapod_raw_writer raw_writer.cpp)
find_package(CLI11 REQUIRED)
target_link_libraries(hexapod_raw_writer PRIVATE fastrtps CLI11::CLI11 hexapod_warnings)
