# The real robot's backend: termios serial ports, the Dynamixel bus of RX-28/RX-64 servos and the
# JY-901 IMU behind its Arduino (its WIT stream folded into the robot's IMU sample: imu_tracker).
hexapod_library(hexapod_dynamixel AREA dynamixel
  SOURCES serial_port.cpp serial_baud.cpp bus.cpp imu_link.cpp imu_tracker.cpp backend.cpp control_table.cpp diagnostics.cpp
  PUBLIC hexapod_protocol hexapod_hw hexapod_servo)
