# hexapod_dds: the DDS plumbing every service shares (participant from XML profiles, ROS names,
# typed writers/readers, listeners, WaitSet, ROS time). No robot logic here.
find_package(fastrtps REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security file checks (security.cpp)

add_library(hexapod_dds STATIC
  context.cpp
  domain.cpp
  listeners.cpp
  names.cpp
  qos_file.cpp
  rate_limited_log.cpp
  security.cpp
  shm_clean.cpp
  signal_watcher.cpp
  waiter.cpp)
set_target_properties(hexapod_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hexapod_dds PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(hexapod_dds
  PUBLIC hexapod_msgs fastrtps spdlog::spdlog
  PRIVATE tinyxml2::tinyxml2 OpenSSL::Crypto hexapod_warnings)
# Where the profiles live in the source tree, for defaults of --qos and for tests.
target_compile_definitions(hexapod_dds PUBLIC HEXAPOD_DEFAULT_QOS_FILE="${HEXAPOD_QOS_DIR}/hexapod_qos.xml")
