# A project whose upper library links a lower one its layer-table entry does not list: the order
# is right, the edge is not, and hexapod_library() must stop the configure naming it (the
# layering test in ../CMakeLists.txt expects its message).
cmake_minimum_required(VERSION 3.25)
project(hexapod_allowlist_probe LANGUAGES CXX)
include(GNUInstallDirs)
add_library(hexapod_warnings INTERFACE)
include("${HEXAPOD_ROOT}/cmake/HexapodTargets.cmake")
set(HEXAPOD_LAYER_low "")
set(HEXAPOD_LAYER_high "")
hexapod_library(hexapod_low AREA low SOURCES probe.cpp)
hexapod_library(hexapod_high AREA high SOURCES probe.cpp PUBLIC hexapod_low)
