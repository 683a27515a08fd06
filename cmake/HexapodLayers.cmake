# The architecture table, as the build enforces it: per folder of src/, the project folders its
# libraries and programs may link directly (besides their own). hexapod_library() and
# hexapod_executable() stop the configure on any other edge, naming it; README.md's
# "may depend on" column is checked against this list (tests/layering, ctest -R layering).
# External libraries (Eigen, Fast DDS, MuJoCo, ...) are not listed here.
set(HEXAPOD_LAYER_core "")
set(HEXAPOD_LAYER_fuzzy "")
set(HEXAPOD_LAYER_servo core)
set(HEXAPOD_LAYER_hw core)
set(HEXAPOD_LAYER_supervisor core hw)
set(HEXAPOD_LAYER_proc "")
set(HEXAPOD_LAYER_protocol core)
set(HEXAPOD_LAYER_dynamixel protocol hw servo)
set(HEXAPOD_LAYER_emulator protocol servo)
set(HEXAPOD_LAYER_sim hw servo)
set(HEXAPOD_LAYER_msgs "")
set(HEXAPOD_LAYER_dds msgs)
set(HEXAPOD_LAYER_mcap "")
set(HEXAPOD_LAYER_urdf core)
set(HEXAPOD_LAYER_service supervisor core hw servo dds fuzzy urdf)
set(HEXAPOD_LAYER_apps service sim dynamixel)
set(HEXAPOD_LAYER_record dds mcap service)
set(HEXAPOD_LAYER_experiment core dds sim servo proc supervisor service hw)
set(HEXAPOD_LAYER_interop "")
