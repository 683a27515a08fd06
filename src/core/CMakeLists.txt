# The pure maths: Eigen, yaml-cpp and the project's own headers; no DDS, serial or MuJoCo.
hexapod_library(hexapod_core AREA core
  SOURCES model.cpp kinematics.cpp stability.cpp gait.cpp periodic_gait.cpp posture.cpp control_core.cpp paths.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp)
# Where data files are found when the executable is not installed (paths.cpp).
target_compile_definitions(hexapod_core PRIVATE
  HEXAPOD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEXAPOD_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/hexapod_dds")
