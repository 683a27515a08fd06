// hexapod_gateway: the hardware gateway service (loopback, MuJoCo simulation, Dynamixel bus).
#include <atomic>
#include <cmath>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "hexapod/core/paths.hpp"
#include "hexapod/core/units.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/service/realtime.hpp"
#include "hexapod/dynamixel/backend.hpp"
#include "hexapod/hw/loopback.hpp"
#include "hexapod/service/gateway.hpp"
#include "hexapod/service/servo_options.hpp"
#include "hexapod/sim/sim_backend.hpp"
#include "hexapod/sim/world_draw.hpp"

namespace {

struct BackendChoice {
  std::string backend = "loopback";
  double roll_deg = 0.0, pitch_deg = 0.0;  // loopback
  hexapod::sim::SimOptions sim;
  std::string render;                       // sim: PNG of the robot at the end
  std::string world = "nominal", world_ranges;  // sim: a randomised world (sim/world_draw.hpp)
  std::uint64_t world_seed = 0;             // 0: --seed
  hexapod::dynamixel::DynamixelOptions bus;
  bool insecure = false;                    // dynamixel without --secure, on purpose
};

void add_backend_options(CLI::App& app, BackendChoice& b) {
  app.add_option("--backend", b.backend, "loopback | sim | dynamixel")->capture_default_str()->check(CLI::IsMember({"loopback", "sim", "dynamixel"}));
  app.add_option("--roll-deg", b.roll_deg, "loopback: fixed IMU roll gamma, deg")->capture_default_str()->group("Loopback");
  app.add_option("--pitch-deg", b.pitch_deg, "loopback: fixed IMU pitch beta, deg")->capture_default_str()->group("Loopback");
  app.add_option("--slope-deg", b.sim.slope_deg, "sim: incline, deg")->capture_default_str()->group("Simulation")->check(CLI::Range(0.0, 60.0));
  app.add_option("--slope-direction-deg", b.sim.slope_direction_deg, "sim: uphill direction from the robot's heading, deg (0: faces uphill)")->capture_default_str()->group("Simulation");
  app.add_option("--foot-friction", b.sim.foot_friction, "sim: friction coefficient of the feet")->capture_default_str()->group("Simulation");
  app.add_option("--seed", b.sim.seed, "sim: seed of the IMU noise")->capture_default_str()->group("Simulation");
  app.add_option("--overturn-deg", b.sim.overturn_tilt_deg, "sim: body tilt from the slope normal that counts as overturned, deg")->capture_default_str()->group("Simulation");
  app.add_option("--world", b.world, "sim: nominal (the robot description, a flat even incline) or randomised (friction, "
                 "masses, COM, IMU bias, latency, servo settings, rough ground and a slope error drawn from "
                 "--world-ranges by --world-seed: the world hexapod_experiment --world randomised runs for that seed)")
      ->capture_default_str()->group("Simulation")->check(CLI::IsMember({"nominal", "randomised"}));
  app.add_option("--world-seed", b.world_seed, "sim: which randomised world [default: --seed]")->group("Simulation")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000}));
  app.add_option("--world-ranges", b.world_ranges, "sim: ranges of a randomised world [default: config/world_ranges.yaml]")
      ->group("Simulation");
  app.add_option("--render", b.render, "sim: write a PNG of the robot when the gateway stops")->group("Simulation");
  app.add_option("--servo-port", b.bus.servo_port, "dynamixel: servo bus device (e.g. /dev/ttyUSB0)")->group("Dynamixel");
  app.add_option("--imu-port", b.bus.imu_port, "dynamixel: JY-901 relay device (e.g. /dev/ttyACM0); empty: no IMU")->group("Dynamixel");
  app.add_option("--servo-baud", b.bus.servo_baud, "dynamixel: bus baud rate")->capture_default_str()->group("Dynamixel");
  app.add_option("--imu-baud", b.bus.imu_baud, "dynamixel: IMU baud rate (115200 or 9600)")->capture_default_str()->group("Dynamixel");
  app.add_option("--reply-timeout-us", b.bus.reply_timeout_us, "dynamixel: per-transaction reply timeout, us")->capture_default_str()->group("Dynamixel");
  app.add_flag("--allow-partial", b.bus.allow_partial, "dynamixel: run with servos missing at start-up (bench work)")->group("Dynamixel");
  app.add_flag("--insecure", b.insecure, "dynamixel: run the real robot without --secure. Anyone on the DDS domain can then "
                                         "walk it, drive its joints or cut its torque; the gateway says so at start and on "
                                         "/diagnostics for as long as it runs. Without this flag, --backend dynamixel "
                                         "needs --secure DIR (docs/security.md)")->group("Dynamixel");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hexapod::service;
  CLI::App app{"hexapod_gateway: publishes the robot's joint states, IMU and diagnostics over DDS and executes\n"
               "joint commands through last-line safety (joint limits, rate limits, NaN checks)."};
  GatewayOptions o;
  o.common.identity = "gateway";
  BackendChoice b;
  add_common_options(app, o.common);
  add_stats_window_option(app, o.common);
  add_backend_options(app, b);
  RealtimeOptions rt;
  add_realtime_options(app, rt);
  ServoControlFlags servo_flags;
  add_servo_control_options(app, servo_flags, b.sim.bus_latency);
  app.add_flag("--lockstep", o.lockstep, "Advance the backend one period per joint command (sim: deterministic, faster than real time)");
  app.add_option("--safe-timeout", o.safe_timeout, "Seconds without joint commands before the safe state")->capture_default_str()->check(CLI::Range(0.05, 60.0));
  app.add_option("--safe-state", o.safe_state, "stand: standing pose, torque on; relax: standing pose, then torque off")->capture_default_str()->check(CLI::IsMember({"stand", "relax"}));
  std::string at_start;
  app.add_option("--at-start", at_start, "Until the first joint command: relax (torque off, no goal written) or hold (torque on, goal = "
                 "the measured position). Default: relax with --backend dynamixel, hold otherwise")
      ->check(CLI::IsMember({"relax", "hold"}));
  app.add_option("--wait-subscribers", o.wait_subscribers, "Start only once this many participants read the robot's state (counted on the IMU topic, which control and recorders read)")
      ->capture_default_str()->check(CLI::Range(0, 64));
  app.add_option("--hold-limit", o.hold_limit, "Seconds a hold with torque on may last (a fault, a second writer, no commands) "
                 "before the gateway sits the robot down and turns torque off; default: safety.hold_limit of the robot description")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--speed-fraction", o.speed_fraction, "Share of each servo's speed the safety filter allows, (0, 1]")->capture_default_str()->check(CLI::Range(0.01, 1.0));
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(o.common);
    if (b.backend == "dynamixel" && b.bus.servo_port.empty()) throw CLI::ValidationError("--servo-port", "required with --backend dynamixel");
    if (o.lockstep && b.backend == "dynamixel") throw CLI::ValidationError("--lockstep", "a real robot cannot run in lockstep");
    // Closed by default on hardware (docs/security.md): an unsecured robot is a choice, never a default.
    if (b.backend == "dynamixel" && o.common.secure_dir.empty() && !b.insecure)
      throw CLI::ValidationError("--secure", "--backend dynamixel needs --secure DIR (scripts/make-certs.sh, docs/security.md), "
                                             "or --insecure to run the real robot unprotected: anyone on DDS domain " +
                                             std::to_string(hexapod::dds::domain_id_from_env()) + " could move it");
    if (b.insecure && b.backend != "dynamixel") throw CLI::ValidationError("--insecure", "only with --backend dynamixel");
    if (b.insecure && !o.common.secure_dir.empty()) throw CLI::ValidationError("--insecure", "and --secure contradict each other");
    o.at_start = !at_start.empty() ? at_start : b.backend == "dynamixel" ? "relax" : "hold";
    check_realtime_options(rt);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_gateway: %s\n", e.what());
    return kExitUsage;
  }
  try {
    const hexapod::RobotModel model = hexapod::load_robot_model(o.common.robot_file);
    b.sim.servo_control = b.bus.servo_control = servo_control(o.common.robot_file, servo_flags);
    if (b.backend == "dynamixel" && o.common.secure_dir.empty()) {  // docs/security.md
      o.insecure_warning = "--insecure: anyone on DDS domain " + std::to_string(hexapod::dds::domain_id_from_env()) +
                           " can move this robot";
      spdlog::warn("hexapod_gateway: real hardware without --secure (--insecure): anyone on DDS domain {} can publish "
                   "joint commands and move this robot; run every service with --secure DIR (docs/security.md)",
                   hexapod::dds::domain_id_from_env());
    }
    std::unique_ptr<hexapod::hw::HardwareInterface> hw;
    hexapod::sim::SimBackend* sim = nullptr;
    if (b.backend == "loopback") {
      hw = hexapod::hw::make_loopback_backend(model, {hexapod::deg_to_rad(b.roll_deg), hexapod::deg_to_rad(b.pitch_deg)});
    } else if (b.backend == "sim") {
      b.sim.control_period = 1e-3 * o.common.period_ms;
      b.sim.mode = o.lockstep ? hexapod::sim::StepMode::kLockstep : hexapod::sim::StepMode::kRealtime;
      if (b.world == "randomised") {
        const auto ranges = hexapod::sim::load_world_ranges(
            b.world_ranges.empty() ? hexapod::data_path("config/world_ranges.yaml") : b.world_ranges);
        const auto w = hexapod::sim::draw_world(ranges, b.world_seed != 0 ? b.world_seed : b.sim.seed);
        hexapod::sim::apply_world(w, b.sim);
        spdlog::info("gateway: randomised world {}: {}", w.seed, hexapod::sim::world_csv_row(w));
      }
      auto s = hexapod::sim::make_sim_backend(model, b.sim);
      sim = s.get();
      o.truth = [sim](hexapod_msgs::msg::SimTruth& t) {
        hexapod::sim::SimTelemetry tel;
        sim->telemetry(tel);
        t.sim_time(tel.sim_time);
        for (std::size_t i = 0; i < 3; ++i) t.body_position()[i] = tel.body_position[i];
        for (std::size_t i = 0; i < 4; ++i) t.body_orientation()[i] = tel.body_orientation[i];
        t.tilt_deg(tel.tilt_deg);
        t.distance_m(tel.distance_m);
        t.uphill_m(tel.uphill_m);
        for (std::size_t i = 0; i < hexapod::kLegs; ++i) t.foot_contact()[i] = tel.foot_contact[i];
        for (std::size_t i = 0; i < 3; ++i) t.com_position()[i] = tel.com_position[i];
        t.true_margin_m(tel.true_margin_m);
        t.overturned(tel.overturned);
        if (tel.overturned && t.overturn_cause().empty()) t.overturn_cause(hexapod::sim::to_string(tel.cause));
      };
      if (!b.render.empty())
        o.before_stop = [sim, path = b.render] {
          try {
            sim->render_png(path, 800, 600);
            spdlog::info("gateway: picture of the robot written to {}", path);
          } catch (const std::exception& e) {
            spdlog::error("gateway: cannot render {}: {}", path, e.what());
          }
        };
      hw = std::move(s);
    } else {
      hw = hexapod::dynamixel::make_dynamixel_backend(model, b.bus);
    }
    // The watcher first: it blocks SIGINT/SIGTERM in every thread created after it (DDS ones too).
    std::atomic<GatewayService*> running{nullptr};
    std::atomic<bool> stop_early{false};
    hexapod::dds::SignalWatcher signals([&](int) {
      stop_early = true;
      if (auto* s = running.load()) s->stop();
    });
    int rc = kExitOk;
    {
      // Real-time priority before the participant exists: its receive and event threads inherit it, so
      // a loaded machine cannot starve the sensor path the loop waits on (measured: docs/reliability-load.md).
      // Not in lockstep: paced by messages, where real-time threads of two runs on one host starved
      // each other's recorders (all their threads busy at 48-50 on both cores).
      const RealtimeSetup realtime = setup_realtime(rt, "gateway", o.common.period_ms, 50, !o.lockstep);
      o.common.event_log = realtime.events.get();
      GatewayService service(o, model, std::move(hw));
      running = &service;
      if (stop_early) service.stop();
      rc = service.run();
      if (realtime.events) realtime.events->stop();
      running = nullptr;
    }
    return rc;
  } catch (const hexapod::ModelError& e) {
    spdlog::error("hexapod_gateway: {}", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    spdlog::error("hexapod_gateway: {}", e.what());
    return kExitConfig;
  }
}
