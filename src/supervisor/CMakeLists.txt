# The services' policy without DDS: the gateway's cycle (GatewayCore), the control's supervisor
# around the control core (ControlSupervisor), its sensor watchdog and its sensor writers. Unit-tested in
# tests/supervisor; composed by src/service (over DDS) and src/experiment (in-process).
hexapod_library(hexapod_supervisor AREA supervisor
  SOURCES gateway_core.cpp planned_sit.cpp sensor_watch.cpp sensor_writers.cpp control_supervisor.cpp
  PUBLIC hexapod_core hexapod_hw
  PRIVATE spdlog::spdlog)
