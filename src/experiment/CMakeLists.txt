# hexapod_experiment: the paper's incline experiments, through real gateway and control processes
# (--engine dds) or in one process (the study's modes).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

hexapod_library(hexapod_experiment_lib AREA experiment
  SOURCES record.cpp recorder.cpp run.cpp progress.cpp inproc.cpp stats.cpp study.cpp
  PUBLIC hexapod_core hexapod_dds hexapod_sim hexapod_servo hexapod_proc
  PRIVATE hexapod_hw hexapod_supervisor)

hexapod_executable(hexapod_experiment SOURCES experiment_main.cpp experiment_cli.cpp experiment_modes.cpp
  LIBS hexapod_experiment_lib hexapod_service CLI11::CLI11 nlohmann_json::nlohmann_json)
# Next to hexapod_gateway and hexapod_control, in the build tree as when installed: it finds them there.
set_target_properties(hexapod_experiment PROPERTIES RUNTIME_OUTPUT_DIRECTORY "$<TARGET_FILE_DIR:hexapod_gateway>")
add_dependencies(hexapod_experiment hexapod_gateway hexapod_control hexapod_record)
