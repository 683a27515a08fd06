// hexapod_state_publisher: robot_description, /tf, /tf_static and the stability markers.
#include <atomic>
#include <cctype>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/service/state_publisher.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::service;
  CLI::App app{"hexapod_state_publisher: publishes the robot's URDF (/NS/robot_description), its TF tree from the\n"
               "measured joint states and IMU (/tf, /tf_static; root frame NS/G, gravity-aligned) and the stability\n"
               "picture (/NS/stability_markers), so RViz or Foxglove show the robot with no ROS 2 node running.\n"
               "Reads only; commands nothing."};
  StatePublisherOptions o;
  o.common.identity = "state_publisher";  // DDS-Security: its own grant (scripts/make-certs.sh)
  add_common_options(app, o.common);
  std::string prefix;
  auto* prefix_opt = app.add_option("--frame-prefix", prefix,
                                    "Prefix of every TF frame name, e.g. 'r1/' ('' for none) [default: the namespace and '/']");
  app.add_option("--robot-name", o.robot_name, "<robot name> in the URDF")->capture_default_str();
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(o.common);
    if (*prefix_opt) {
      for (const char c : prefix)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/'))
          throw CLI::ValidationError("--frame-prefix", "'" + prefix + "' may hold only letters, digits, '_' and '/'");
      o.frame_prefix = prefix;
    }
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_state_publisher: %s\n", e.what());
    return kExitUsage;
  }
  try {
    const hexapod::RobotModel model = hexapod::load_robot_model(o.common.robot_file);
    std::atomic<StatePublisher*> running{nullptr};
    std::atomic<bool> stop_early{false};
    hexapod::dds::SignalWatcher signals([&](int) {  // first: blocks SIGINT/SIGTERM in every later thread
      stop_early = true;
      if (auto* s = running.load()) s->stop();
    });
    StatePublisher service(o, model);
    running = &service;
    if (stop_early) service.stop();
    const int rc = service.run();
    running = nullptr;
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("hexapod_state_publisher: {}", e.what());
    return kExitConfig;
  }
}
