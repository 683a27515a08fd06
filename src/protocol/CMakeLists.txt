# Pure codecs of what comes over the serial lines (no I/O): Dynamixel Protocol 1.0 and the
# JY-901's WIT frames. Also compiled into the libFuzzer targets of fuzz/.
hexapod_library(hexapod_protocol AREA protocol
  SOURCES dynamixel.cpp packet_parser.cpp wit.cpp
  PUBLIC hexapod_core)
