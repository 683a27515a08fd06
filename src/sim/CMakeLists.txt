# The simulated robot: MuJoCo 2.2 (Debian libmujoco-dev; its CMake config needs libqhull-dev),
# headless rendering through EGL, PNG through libpng.
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)

hexapod_library(hexapod_sim AREA sim
  SOURCES errors.cpp mjcf.cpp world.cpp servo.cpp imu.cpp sim_backend.cpp render.cpp png_writer.cpp
          world_draw.cpp
  PUBLIC hexapod_hw hexapod_servo mujoco::mujoco Eigen3::Eigen
  PRIVATE OpenGL::EGL PNG::PNG yaml-cpp)
hexapod_executable(hexapod_mjcf SOURCES mjcf_main.cpp LIBS hexapod_sim CLI11::CLI11)
