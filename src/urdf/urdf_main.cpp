// hexapod_urdf: writes the URDF generated from the robot description, for robot_state_publisher
// and RViz on a ROS 2 machine (docs/interop.md).
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "hexapod/core/model.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/urdf/urdf.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate the URDF of the hexapod from the robot description (config/robot.yaml)"};
  std::string robot_path = hexapod::data_path("config/robot.yaml");
  std::string out_path;
  std::string name = "hexapod";
  app.add_option("--robot", robot_path, "robot description (YAML)")->capture_default_str();
  app.add_option("--out", out_path, "URDF file to write ('-' for stdout)")->required();
  app.add_option("--name", name, "robot name in the URDF")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const hexapod::RobotModel robot = hexapod::load_robot_model(robot_path);
    const std::string xml = hexapod::interop::make_urdf(robot, name);
    if (out_path == "-") {
      std::cout << xml;
      return 0;
    }
    std::ofstream out(out_path);
    out << xml;
    out.close();
    if (!out) {
      std::cerr << "hexapod_urdf: cannot write " << out_path << "\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "hexapod_urdf: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
