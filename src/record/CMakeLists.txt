# Recording a robot's topics into MCAP (hexapod_record): the ros2idl schemas from idl/, and the
# recorder that writes every sample of every topic as it arrives.
find_package(nlohmann_json REQUIRED)
hexapod_library(hexapod_recording AREA record
  SOURCES schema.cpp mcap_recorder.cpp replayer.cpp
  PUBLIC hexapod_dds hexapod_mcap)
hexapod_executable(hexapod_record SOURCES record_main.cpp LIBS hexapod_recording hexapod_service nlohmann_json::nlohmann_json)
hexapod_executable(hexapod_replay SOURCES replay_main.cpp LIBS hexapod_recording hexapod_service)
# Beside the services in the build tree, as when installed.
set_target_properties(hexapod_record hexapod_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<TARGET_FILE_DIR:hexapod_gateway>")
