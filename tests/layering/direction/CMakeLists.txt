# A project whose lower library links a higher one defined after it: hexapod_library() must stop
# the configure (the layering test in ../CMakeLists.txt expects its message).
cmake_minimum_required(VERSION 3.25)
project(hexapod_direction_probe LANGUAGES CXX)
include(GNUInstallDirs)
add_library(hexapod_warnings INTERFACE)
include("${HEXAPOD_ROOT}/cmake/HexapodTargets.cmake")
hexapod_library(hexapod_low AREA low SOURCES probe.cpp PUBLIC hexapod_high)
hexapod_library(hexapod_high AREA high SOURCES probe.cpp)
