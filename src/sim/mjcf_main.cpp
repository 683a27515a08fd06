// hexapod_mjcf: writes the MuJoCo model generated from the robot description, for inspection
// and for MuJoCo's own viewer (`simulate FILE`), optionally with a headless picture of it.
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "hexapod/core/model.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/sim/mjcf.hpp"
#include "hexapod/sim/render.hpp"
#include "hexapod/sim/world.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate the MuJoCo model (MJCF) of the hexapod on an incline from config/robot.yaml"};
  std::string robot_path = hexapod::data_path("config/robot.yaml");
  std::string out_path;
  std::string png_path;
  hexapod::sim::WorldSpec world;
  int width = 800, height = 600;
  app.add_option("--robot", robot_path, "robot description (YAML)")->capture_default_str();
  app.add_option("--slope-deg", world.slope_deg, "incline (deg)")->capture_default_str();
  app.add_option("--slope-direction-deg", world.slope_direction_deg,
                 "uphill direction from the robot's heading, CCW (deg); 0 = faces uphill")->capture_default_str();
  app.add_option("--foot-friction", world.foot_friction, "foot pad friction coefficient")->capture_default_str();
  app.add_option("--out", out_path, "MJCF file to write ('-' for stdout)")->required();
  app.add_option("--png", png_path, "also render the standing robot to this PNG (headless EGL)");
  app.add_option("--width", width, "PNG width")->capture_default_str();
  app.add_option("--height", height, "PNG height")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const hexapod::RobotModel robot = hexapod::load_robot_model(robot_path);
    const std::string xml = hexapod::sim::generate_mjcf(robot, world);
    hexapod::sim::SimWorld loaded(xml, robot);  // proves MuJoCo accepts what we write
    if (out_path == "-") {
      std::cout << xml;
    } else {
      std::ofstream out(out_path);
      out << xml;
      out.close();
      if (!out) {
        std::cerr << "hexapod_mjcf: cannot write " << out_path << "\n";
        return 1;
      }
    }
    if (!png_path.empty()) {
      hexapod::sim::CameraSpec camera;
      camera.lookat_body = loaded.torso_body();
      hexapod::sim::render_png(loaded, png_path, width, height, camera);
    }
  } catch (const std::exception& e) {
    std::cerr << "hexapod_mjcf: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
