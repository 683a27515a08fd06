# hexapod_dds: the DDS plumbing every service shares (participant from XML profiles, ROS names,
# typed writers/readers, listeners, WaitSet, ROS time). No robot logic here.
find_package(fastrtps REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security file checks (security.cpp)

hexapod_library(hexapod_dds AREA dds
  SOURCES checked_type.cpp context.cpp domain.cpp event_log.cpp fastdds_log.cpp listeners.cpp names.cpp qos_file.cpp rate_limited_log.cpp security.cpp
          shm_clean.cpp signal_watcher.cpp waiter.cpp
  PUBLIC hexapod_msgs fastrtps spdlog::spdlog
  PRIVATE tinyxml2::tinyxml2 OpenSSL::Crypto)
