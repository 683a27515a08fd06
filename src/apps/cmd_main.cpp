// hexapod_cmd: sends one GaitCommand and waits for the control service's verdict in GaitState;
// walk --for S stays and renews the walk's short lease until S has passed, then stops the robot.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <random>
#include <thread>

#include <spdlog/spdlog.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/service/options.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using hexapod_msgs::msg::GaitCommand_Constants::RENEW;
using hexapod_msgs::msg::GaitCommand_Constants::STOP;

// --background: the parent exits with the verdict's code once the child (which does the work,
// renewals included) writes it; nothing DDS exists yet when this forks.
int fork_to_background(int& verdict_fd) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::close(fds[0]);
    verdict_fd = fds[1];
    return -2;  // the child goes on
  }
  ::close(fds[1]);
  unsigned char code = hexapod::service::kExitFailure;
  const bool got = ::read(fds[0], &code, 1) == 1;
  if (!got) {  // the child ended without a verdict: its own status
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : hexapod::service::kExitFailure;
  }
  return code;
}

void tell_parent(int& verdict_fd, int code) {
  if (verdict_fd < 0) return;
  const auto c = static_cast<unsigned char>(code);
  if (::write(verdict_fd, &c, 1) != 1) std::fprintf(stderr, "hexapod_cmd: could not report to the parent\n");
  ::close(verdict_fd);
  verdict_fd = -1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexapod::service;
  namespace dds = hexapod::dds;
  CLI::App app{"hexapod_cmd: sends a gait command (stand, walk, stop, relax) to the control service and exits 0\n"
               "only when GaitState reports it accepted; otherwise prints the reason and exits non-zero."};
  CommonOptions common;
  common.identity = "operator";  // --secure: the identity that may send gait commands
  std::string command, controller = "fuzzy", gait = "tripod";
  double step_length = 0.0, step_height = 0.0, period = 0.0, timeout = 5.0, walk_for = 0.0, lease = 2.0;
  bool background = false;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
  app.add_option("command", command, "stand | walk | stop | relax")->required()->check(CLI::IsMember({"stand", "walk", "stop", "relax"}));
  add_common_options(app, common);
  auto* length_opt = app.add_option("--step-length", step_length, "walk: stride per step, m [default: the robot description's]");
  auto* height_opt = app.add_option("--step-height", step_height, "walk: foot lift, m [default: the robot description's]");
  auto* period_opt = app.add_option("--gait-period", period, "walk: one gait cycle (the tripod's steps 2, 3, 4), s [default: the "
                                    "robot description's]");
  app.add_option("--for", walk_for, "walk: seconds to walk on the robot's clock (the joint states' stamps; a lockstep "
                 "simulation's own time); hexapod_cmd stays, renews the walk's lease every quarter lease, then sends STOP "
                 "(Ctrl-C or SIGTERM stop it early). 0: one lease, and exit at the verdict")
      ->capture_default_str()->check(CLI::Range(0.0, 86400.0));
  app.add_option("--lease", lease, "walk: the lease, s: a robot whose renewals stop (this process frozen or gone, its link "
                 "down) stops within one lease and the gait's next safe phase")->capture_default_str()->check(CLI::Range(0.1, 5.0));
  app.add_flag("--background", background, "walk --for: exit with the verdict's code once accepted; a child process keeps "
               "renewing (it ends at --for, on another sender's command, or when the control service stops answering)");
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
  const bool renewing = code == 1 && walk_for > 0.0;
  int verdict_fd = -1;
  if (background && renewing) {
    const int rc = fork_to_background(verdict_fd);
    if (rc == -1) {
      std::perror("hexapod_cmd: --background");
      return kExitFailure;
    }
    if (rc >= 0) return rc;
  }
  // SIGINT/SIGTERM end the wait with exit 130 and the participant deleted (a process killed by
  // the signal would leave its shared-memory segments behind).
  std::atomic<bool> interrupted{false};
  dds::SignalWatcher signals([&](int) { interrupted = true; });
  try {
    dds::Context ctx(context_options(common));
    auto writer = ctx.create_writer<hexapod_msgs::msg::GaitCommand>(dds::topics::kGaitCommand, dds::profiles::kGaitCommand.writer);
    auto reader = ctx.create_reader<hexapod_msgs::msg::GaitState>(dds::topics::kGaitState, dds::profiles::kState.reader);
    std::optional<dds::Reader<sensor_msgs::msg::JointState>> joint_states;  // walk --for: the robot's clock
    if (renewing) joint_states.emplace(ctx.create_reader<sensor_msgs::msg::JointState>(dds::topics::kJointStates,
                                                                                       dds::profiles::kSensorStream.reader));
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
    // The verdict on command id: accepted (1), rejected (0, reason printed), none by deadline (-1).
    hexapod_msgs::msg::GaitState state;
    auto verdict = [&](std::uint32_t id, auto until, bool interruptible = true) -> int {
      while (Clock::now() < until && !(interruptible && interrupted.load())) {
        while (reader.take_latest(state))
          if (state.last_command_id() == id) return state.last_command_accepted() ? 1 : 0;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      return -1;
    };
    auto stop = [&] {
      hexapod_msgs::msg::GaitCommand s = msg;
      s.header().stamp(dds::ros_now());
      s.command(STOP);
      s.command_id(msg.command_id() + 2);  // odd, not the walk's
      s.lease_duration(0.0);
      writer.write(s);
      return verdict(s.command_id(), Clock::now() + std::chrono::duration<double>(timeout), false);
    };
    writer.write(msg);
    const int v = verdict(msg.command_id(), deadline);
    if (v < 0) {
      if (interrupted.load()) {
        // The walk may be accepted already (its verdict on the way): a SIGTERM must not leave it
        // walking until its lease ends.
        if (code == 1) std::printf("interrupted before the verdict: stop %s\n", stop() > 0 ? "accepted" : "not answered");
        return kExitInterrupted;
      }
      std::fprintf(stderr, "hexapod_cmd: no verdict for command %u within %.1f s\n", msg.command_id(), timeout);
      tell_parent(verdict_fd, kExitTimeout);
      return kExitTimeout;
    }
    if (v == 0) {
      std::fprintf(stderr, "rejected: %s\n", state.reason().c_str());
      tell_parent(verdict_fd, kExitFailure);
      return kExitFailure;
    }
    std::printf("accepted: %s (phase %u, controller %s)\n", command.c_str(), state.phase(), controller.c_str());
    std::fflush(stdout);
    tell_parent(verdict_fd, kExitOk);
    if (!renewing) return kExitOk;
    // Renewals: RENEW with the walk's id every quarter lease. Each answer says the control is
    // there; a refusal or another sender's command ends this walk, silence for a lease too.
    const auto start = Clock::now();
    sensor_msgs::msg::JointState js;
    double first_stamp = -1.0, robot_elapsed = 0.0;  // s, on the joint states' stamps
    auto walked_enough = [&] {
      while (joint_states->take_latest(js)) {
        const double t = js.header().stamp().sec() + 1e-9 * js.header().stamp().nanosec();
        if (first_stamp < 0.0) first_stamp = t;
        robot_elapsed = t - first_stamp;
      }
      return robot_elapsed >= walk_for;
    };
    const auto every = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(lease / 4.0));
    auto answered = start;
    auto next = start + every;
    hexapod_msgs::msg::GaitCommand renew = msg;
    renew.command(RENEW);
    while (!walked_enough()) {
      if (interrupted.load()) {
        stop();
        std::printf("interrupted: stop sent after %.1f s of walking\n", std::chrono::duration<double>(Clock::now() - start).count());
        return kExitInterrupted;
      }
      while (reader.take_latest(state)) {
        // Another sender's refused command changes nothing here (a stale renewal, a bad request).
        if (state.last_command_id() != msg.command_id() && !state.last_command_accepted()) continue;
        if (state.last_command_id() != msg.command_id()) {
          std::printf("walk ended by command %u of another sender after %.1f s\n", state.last_command_id(),
                      std::chrono::duration<double>(Clock::now() - start).count());
          return kExitOk;
        }
        if (!state.last_command_accepted()) {
          std::fprintf(stderr, "walk ended: %s\n", state.reason().c_str());
          return kExitFailure;
        }
        answered = Clock::now();
      }
      // GaitState comes at least once a second with this walk as its last command.
      if (Clock::now() - answered > std::chrono::duration<double>(lease + 2.0)) {
        std::fprintf(stderr, "hexapod_cmd: no answer from the control service for %.1f s: the robot stops by itself at the "
                     "end of its lease\n", lease + 2.0);
        return kExitTimeout;
      }
      if (Clock::now() >= next) {
        renew.header().stamp(dds::ros_now());
        writer.write(renew);
        next = Clock::now() + every;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const int s = stop();
    std::printf("walked %.1f s: %s\n", walk_for, s > 0 ? "stop accepted" : "stop not answered (the lease ends the walk)");
    return s > 0 ? kExitOk : kExitTimeout;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_cmd: %s\n", e.what());
    return kExitConfig;
  }
}
