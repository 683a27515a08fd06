cmake_minimum_required(VERSION 3.25)
project(hexapod_dds VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(HEXAPOD_WERROR "Treat warnings as errors (on in scripts/test.sh and CI)" OFF)
option(HEXAPOD_BUILD_TESTS "Build the tests" ON)
option(HEXAPOD_BUILD_BENCH "Build the benchmarks" ON)
option(HEXAPOD_FUZZERS "Only the libFuzzer targets of fuzz/ and the libraries they link, instrumented (clang; scripts/run-fuzzers.sh)" OFF)
option(HEXAPOD_UNIT_TESTS_ONLY "Only the pure unit tests (core, fuzzy, hw), as the container build stage runs" OFF)

# Warnings for our own targets only (generated DDS code gets none).
add_library(hexapod_warnings INTERFACE)
target_compile_options(hexapod_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(HEXAPOD_WERROR)
  target_compile_options(hexapod_warnings INTERFACE -Werror)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 QUIET)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

# The source tree's data files (tests read these; installed programs find share/hexapod_dds).
set(HEXAPOD_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")
set(HEXAPOD_QOS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/qos")

include(cmake/HexapodTargets.cmake)
if(HEXAPOD_FUZZERS)
  # Every library the fuzzers link is compiled with the fuzzer's coverage and the sanitizers.
  add_compile_options(-g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=all -fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
  foreach(area core servo hw protocol dynamixel emulator msgs dds)
    add_subdirectory(src/${area})
  endforeach()
  add_subdirectory(fuzz)
  return()
endif()

# One folder per target, in dependency order (README: the architecture table).
foreach(area core fuzzy servo hw supervisor proc protocol dynamixel emulator sim msgs dds mcap urdf service apps record experiment interop)
  add_subdirectory(src/${area})
endforeach()

if(HEXAPOD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HEXAPOD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# --- Install: headers, libraries, executables, data files and the hexapod:: CMake package --------
install(DIRECTORY config/ DESTINATION "${CMAKE_INSTALL_DATADIR}/hexapod_dds/config")
install(DIRECTORY qos/ DESTINATION "${CMAKE_INSTALL_DATADIR}/hexapod_dds/qos")
install(PROGRAMS scripts/plot_experiment.py DESTINATION "${CMAKE_INSTALL_DATADIR}/hexapod_dds/scripts")
install(DIRECTORY idl/ DESTINATION "${CMAKE_INSTALL_DATADIR}/hexapod_dds/idl" FILES_MATCHING PATTERN "*.idl")
include(CMakePackageConfigHelpers)
set(HEXAPOD_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/hexapod")
install(EXPORT hexapodTargets NAMESPACE hexapod:: DESTINATION "${HEXAPOD_CMAKE_DIR}" COMPONENT dev)
configure_package_config_file(cmake/hexapodConfig.cmake.in "${PROJECT_BINARY_DIR}/hexapodConfig.cmake"
  INSTALL_DESTINATION "${HEXAPOD_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/hexapodConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/hexapodConfig.cmake" "${PROJECT_BINARY_DIR}/hexapodConfigVersion.cmake"
  DESTINATION "${HEXAPOD_CMAKE_DIR}" COMPONENT dev)
