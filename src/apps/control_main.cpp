// hexapod_control: the control service.
#include <atomic>
#include <cstdio>

#include <spdlog/spdlog.h>

#include "hexapod/fuzzy/gain_scheduler.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/service/control.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/service/realtime.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::service;
  CLI::App app{"hexapod_control: tripod gait, COG and stability margin, and the posture controller (none, linear PD,\n"
               "fuzzy PD) of the paper; answers joint states with joint commands over DDS."};
  ControlOptions o;
  o.common.identity = "control";
  std::string controller = "fuzzy";
  add_common_options(app, o.common);
  add_stats_window_option(app, o.common);
  app.add_option("--controller", controller, "none | linear-small | linear-large | fuzzy (a GaitCommand may switch it)")
      ->capture_default_str()->check(CLI::IsMember({"none", "linear-small", "linear-large", "fuzzy"}));
  app.add_option("--fuzzy", o.fuzzy_file, "Fuzzy rule base, fuzzylite FLL [default: config/fuzzy_pd.fll]");
  std::string law;
  app.add_option("--posture-law", law, "integrating | positional | incremental: how Eqs. 13-14 give the compensation angle "
                                       "[default: the robot description's compensation.law]")
      ->check(CLI::IsMember({"integrating", "positional", "incremental"}));
  app.add_flag("--lockstep", o.lockstep, "The gateway runs --lockstep: the IMU's age is taken from the stamps (simulated "
                                         "time) and the joint states fault after --lockstep-timeout of wall time");
  app.add_option("--lockstep-timeout", o.lockstep_timeout, "s of wall time without a joint state before the fault, with --lockstep")
      ->capture_default_str()->check(CLI::Range(0.1, 60.0));
  RealtimeOptions rt;
  add_realtime_options(app, rt);
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(o.common);
    check_realtime_options(rt);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_control: %s\n", e.what());
    return kExitUsage;
  }
  hexapod::parse_controller(controller.c_str(), o.controller);
  if (!law.empty()) o.posture.law_override = hexapod::parse_posture_law(law.c_str(), o.posture.law);
  if (o.fuzzy_file.empty()) o.fuzzy_file = hexapod::data_path("config/fuzzy_pd.fll");
  try {
    const hexapod::RobotModel model = hexapod::load_robot_model(o.common.robot_file);
    const auto fuzzy = load_fuzzy_schedule(o.fuzzy_file);
    // The watcher first: it blocks SIGINT/SIGTERM in every thread created after it (DDS ones too).
    std::atomic<ControlService*> running{nullptr};
    std::atomic<bool> stop_early{false};
    hexapod::dds::SignalWatcher signals([&](int) {
      stop_early = true;
      if (auto* s = running.load()) s->stop();
    });
    // Real-time priority before the participant exists: its receive and event threads inherit it, so
    // a loaded machine cannot starve the sensor path the loop waits on (measured: docs/reliability-load.md).
    // Not in lockstep: paced by messages, where real-time threads of two runs starve each other.
    const RealtimeSetup realtime = setup_realtime(rt, "control", o.common.period_ms, 49, !o.lockstep);
    o.common.event_log = realtime.events.get();
    ControlService service(o, model, fuzzy.get());
    running = &service;
    if (stop_early) service.stop();
    const int rc = service.run();
    if (realtime.events) realtime.events->stop();
    running = nullptr;
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("hexapod_control: {}", e.what());
    return kExitConfig;
  }
}
