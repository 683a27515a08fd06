# The services and tools as executables: thin main()s around hexapod_service and the backends.
hexapod_executable(hexapod_gateway SOURCES gateway_main.cpp LIBS hexapod_service hexapod_sim hexapod_dynamixel)
hexapod_executable(hexapod_control SOURCES control_main.cpp LIBS hexapod_service)
hexapod_executable(hexapod_cmd SOURCES cmd_main.cpp LIBS hexapod_service)
hexapod_executable(hexapod_monitor SOURCES monitor_main.cpp LIBS hexapod_service)
hexapod_executable(hexapod_state_publisher SOURCES state_publisher_main.cpp LIBS hexapod_service)
