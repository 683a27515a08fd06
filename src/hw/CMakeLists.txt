# The hardware interface every backend implements, last-line safety, and the loopback backend.
hexapod_library(hexapod_hw AREA hw
  SOURCES hardware.cpp safety.cpp loopback.cpp
  PUBLIC hexapod_core)
