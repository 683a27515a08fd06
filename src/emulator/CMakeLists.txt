# Emulated devices on pseudo-terminals: a bus of servos (the servo model behind Protocol 1.0) and
# the IMU's WIT stream, for tests and bench work without the robot.
find_package(CLI11 REQUIRED)
hexapod_library(hexapod_emulator AREA emulator
  SOURCES servo_bus_emulator.cpp pty.cpp
  PUBLIC hexapod_protocol hexapod_servo)
hexapod_executable(hexapod_servo_emulator SOURCES servo_emulator_main.cpp LIBS hexapod_emulator CLI11::CLI11)
hexapod_executable(hexapod_imu_emulator SOURCES imu_emulator_main.cpp LIBS hexapod_emulator CLI11::CLI11)
