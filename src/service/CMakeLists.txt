# The services' DDS shells: options, the gateway and the control service around their policy
# (src/supervisor), the monitor's state, the state publisher (TF, markers), message conversion and the rate loop. src/apps holds their main()s.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

hexapod_library(hexapod_service AREA service
  SOURCES options.cpp servo_options.cpp realtime.cpp rate_loop.cpp latency.cpp convert.cpp gateway.cpp command_writers.cpp
          control.cpp fuzzy_schedule.cpp monitor.cpp rejections.cpp tf_tree.cpp state_publisher.cpp
  PUBLIC hexapod_core hexapod_hw hexapod_servo hexapod_supervisor hexapod_dds hexapod_fuzzy hexapod_urdf_gen CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
