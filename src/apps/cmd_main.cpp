// hexapod_cmd: sends one GaitCommand and waits for the control service's verdict in GaitState.
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include <spdlog/spdlog.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/service/options.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::service;
  namespace dds = hexapod::dds;
  CLI::App app{"hexapod_cmd: sends a gait command (stand, walk, stop, relax) to the control service and exits 0\n"
               "only when GaitState reports it accepted; otherwise prints the reason and exits non-zero."};
  CommonOptions common;
  common.identity = "operator";  // --secure: the identity that may send gait commands
  std::string command, controller = "fuzzy", gait = "tripod";
  double step_length = 0.0, step_height = 0.0, period = 0.0, timeout = 5.0, lease = 0.0;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
  app.add_option("command", command, "stand | walk | stop | relax")->required()->check(CLI::IsMember({"stand", "walk", "stop", "relax"}));
  add_common_options(app, common);
  auto* length_opt = app.add_option("--step-length", step_length, "walk: stride per step, m [default: the robot description's]");
  auto* height_opt = app.add_option("--step-height", step_height, "walk: foot lift, m [default: the robot description's]");
  auto* period_opt = app.add_option("--gait-period", period, "walk: one gait cycle (the tripod's steps 2, 3, 4), s [default: the "
                                    "robot description's]");
  app.add_option("--for", lease, "walk: seconds the walk lasts unless renewed by another walk; 0: the control service's "
                 "default, 60 s (a walk never lasts forever)")->capture_default_str()->check(CLI::Range(0.0, 3600.0));
  auto* vx_opt = app.add_option("--vx", vx, "walk: body velocity forward, m/s (base_link x); any of --vx --vy --yaw-rate walks "
                                          "by velocity instead of --step-length straight ahead");
  auto* vy_opt = app.add_option("--vy", vy, "walk: body velocity to the left, m/s (base_link y)");
  auto* yaw_opt = app.add_option("--yaw-rate", yaw_rate, "walk: turn rate, rad/s, counter-clockwise seen from above");
  app.add_option("--gait", gait, "walk: tripod (the paper's, 3 feet down) | ripple (4) | wave (5); another gait than the "
                 "one walking starts once the robot has stopped and stood")->capture_default_str()
      ->check(CLI::IsMember({"tripod", "ripple", "wave"}));
  app.add_option("--controller", controller, "none | linear-small | linear-large | fuzzy")->capture_default_str()
      ->check(CLI::IsMember({"none", "linear-small", "linear-large", "fuzzy"}));
  app.add_option("--timeout", timeout, "Seconds to wait for the verdict")->capture_default_str()->check(CLI::Range(0.1, 600.0));
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(common);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_cmd: %s\n", e.what());
    return kExitUsage;
  }
  try {
    const hexapod::RobotModel model = hexapod::load_robot_model(common.robot_file);
    if (length_opt->count() == 0) step_length = model.gait.step_length;
    if (height_opt->count() == 0) step_height = model.gait.step_height;
    if (period_opt->count() == 0) period = model.gait.period;
  } catch (const hexapod::ModelError& e) {
    std::fprintf(stderr, "hexapod_cmd: %s\n", e.what());
    return kExitConfig;
  }
  hexapod::ControllerMode mode{};
  hexapod::parse_controller(controller.c_str(), mode);
  const std::uint8_t code = command == "stand" ? 0 : command == "walk" ? 1 : command == "stop" ? 2 : 3;
  // SIGINT/SIGTERM end the wait with exit 130 and the participant deleted (a process killed by
  // the signal would leave its shared-memory segments behind).
  std::atomic<bool> interrupted{false};
  dds::SignalWatcher signals([&](int) { interrupted = true; });
  try {
    dds::Context ctx(context_options(common));
    auto writer = ctx.create_writer<hexapod_msgs::msg::GaitCommand>(dds::topics::kGaitCommand, dds::profiles::kGaitCommand.writer);
    auto reader = ctx.create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, dds::profiles::kState.reader);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    bool matched = false;
    while (!matched && !interrupted.load() && std::chrono::steady_clock::now() < deadline)
      matched = writer.wait_for_readers(1, std::chrono::milliseconds(50));
    if (interrupted.load()) return kExitInterrupted;
    if (!matched) {
      std::fprintf(stderr, "hexapod_cmd: no control service on /%s (domain %u) within %.1f s\n", common.ros_namespace.c_str(), ctx.domain_id(), timeout);
      return kExitTimeout;
    }
    hexapod_msgs::msg::GaitCommand msg;
    msg.header().stamp(dds::ros_now());
    msg.command(code);
    msg.step_length(step_length);
    msg.step_height(step_height);
    msg.period(period);
    msg.controller(static_cast<std::uint8_t>(mode));
    msg.command_id(std::random_device{}() | 1u);  // non-zero, unlikely to repeat
    msg.lease_duration(code == 1 ? lease : 0.0);
    if (vx_opt->count() + vy_opt->count() + yaw_opt->count() > 0) {
      msg.motion(hexapod_msgs::msg::GaitCommand_Constants::MOTION_VELOCITY);
      msg.linear_x(vx);
      msg.linear_y(vy);
      msg.angular_z(yaw_rate);
    }
    msg.gait(gait == "ripple" ? hexapod_msgs::msg::GaitCommand_Constants::GAIT_RIPPLE
             : gait == "wave" ? hexapod_msgs::msg::GaitCommand_Constants::GAIT_WAVE
                              : hexapod_msgs::msg::GaitCommand_Constants::GAIT_TRIPOD);
    writer.write(msg);
    hexapod_msgs::msg::GaitState state;
    while (std::chrono::steady_clock::now() < deadline) {
      if (interrupted.load()) return kExitInterrupted;
      while (reader.take_latest(state)) {
        if (state.last_command_id() != msg.command_id()) continue;
        if (state.last_command_accepted()) {
          std::printf("accepted: %s (phase %u, controller %s)\n", command.c_str(), state.phase(), controller.c_str());
          return kExitOk;
        }
        std::fprintf(stderr, "rejected: %s\n", state.reason().c_str());
        return kExitFailure;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::fprintf(stderr, "hexapod_cmd: no verdict for command %u within %.1f s\n", msg.command_id(), timeout);
    return kExitTimeout;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_cmd: %s\n", e.what());
    return kExitConfig;
  }
}
