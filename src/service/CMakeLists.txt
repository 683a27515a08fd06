# The services' logic: options, the gateway and its policy core, the control service and its
# policy, the monitor's state, the state publisher (TF, markers), message conversion and the rate loop. src/apps holds their main()s.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

hexapod_library(hexapod_service AREA service
  SOURCES options.cpp realtime.cpp rate_loop.cpp latency.cpp convert.cpp gateway.cpp gateway_core.cpp command_writers.cpp
          control.cpp control_policy.cpp fuzzy_schedule.cpp monitor_state.cpp rejections.cpp tf_tree.cpp state_publisher.cpp
  PUBLIC hexapod_core hexapod_hw hexapod_dds hexapod_fuzzy hexapod_urdf_gen CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
