# A downstream package of hexapod_msgs, built in the CI colcon workspace only
# (scripts/ros2-colcon-build.sh): find_package(hexapod_msgs) and its exported targets work.
cmake_minimum_required(VERSION 3.8)
project(hexapod_msgs_check C CXX)

find_package(ament_cmake REQUIRED)
find_package(hexapod_msgs REQUIRED)
add_executable(print_msgs main.cpp)
target_compile_features(print_msgs PRIVATE cxx_std_17)
target_link_libraries(print_msgs ${hexapod_msgs_TARGETS})
install(TARGETS print_msgs DESTINATION lib/${PROJECT_NAME})
ament_package()
