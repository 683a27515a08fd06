# A project of a user of hexapod-dds, built against the installed tree only (find_package).
cmake_minimum_required(VERSION 3.25)
project(hexapod_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hexapod 0.1 REQUIRED)
add_executable(hexapod_consumer main.cpp)
target_link_libraries(hexapod_consumer PRIVATE hexapod::core hexapod::dds)
