# The RX-28 / RX-64 servo: position units and their conversion, and the position loop
# (compliance, punch, backlash, speed and torque limits). One model for the simulator, the
# Dynamixel backend and the bus emulator.
hexapod_library(hexapod_servo AREA servo
  SOURCES units.cpp position_loop.cpp config.cpp
  PUBLIC hexapod_core
  PRIVATE yaml-cpp)
