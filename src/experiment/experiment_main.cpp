// hexapod_experiment: the paper's incline experiments (Figs. 22-26). For each slope x controller
// it runs real hexapod_gateway (--backend sim --lockstep) and hexapod_control processes over DDS,
// or, for a study over seeds and worlds, the same policy in-process; writes per-run CSVs, the
// summaries, then calls scripts/plot_experiment.py for the plots and DIR/report.md.
// The options: experiment_cli.cpp; the modes: experiment_modes.cpp.
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "experiment_cli.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/service/options.hpp"

namespace fs = std::filesystem;
using namespace hexapod::experiment;
using namespace hexapod::service::exit_codes;

int main(int argc, char** argv) {
  CLI::App app{"hexapod_experiment: runs the paper's incline experiments (stability margin with and without\n"
               "posture control, Figs. 22-26) through real hexapod_gateway --backend sim --lockstep and\n"
               "hexapod_control processes over DDS, or in-process for a study over seeds and worlds. Writes\n"
               "DIR/<run>.csv, DIR/summary.csv or DIR/runs.csv, plots and DIR/report.md. Exit 0 when every run\n"
               "completed (an overturn is a result), 1 when a process failed, 4 when a run timed out, 64 on a bad\n"
               "command line, 130 when interrupted."};
  Cli c;
  c.run.qos_file = hexapod::data_path("qos/hexapod_qos.xml");
  c.run.robot_file = hexapod::data_path("config/robot.yaml");
  c.plot_script = hexapod::data_path("scripts/plot_experiment.py");
  add_run_options(app, c);
  add_study_options(app, c);
  add_output_options(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  for (int i = 0; i < argc; ++i) c.command += (i ? " " : "") + std::string(argv[i]);
  if (const int rc = check(app, c); rc >= 0) return rc;
  hexapod::RobotModel model;
  try {
    model = hexapod::load_robot_model(c.run.robot_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
    return kExitConfig;
  }
  std::error_code ec;
  fs::create_directories(c.run.out_dir, ec);
  if (ec || !fs::is_directory(c.run.out_dir)) {
    std::fprintf(stderr, "hexapod_experiment: cannot create output directory %s: %s\n", c.run.out_dir.c_str(),
                 ec.message().c_str());
    return kExitConfig;
  }
  c.run.out_dir = fs::absolute(c.run.out_dir).string();
  spdlog::set_level(spdlog::level::err);  // the recorder's deadline notes would break the bar
  if (c.directions.empty()) c.directions.push_back(c.run.slope_direction_deg);
  // What the gateway processes get from the shared options.
  c.run.posture_law = c.law;
  c.run.randomised = c.world == "randomised";  // the gateway draws the world of --seed
  c.run.world_ranges = c.world_ranges_file;
  c.run.task_m = c.study.task_m;
  for (const auto& [flag, v] : {std::pair<const char*, double>{"--compliance-margin", c.servo_flags.compliance_margin},
                                {"--compliance-slope", c.servo_flags.compliance_slope}, {"--punch", c.servo_flags.punch},
                                {"--torque-limit", c.servo_flags.torque_limit}, {"--backlash-deg", c.servo_flags.backlash_deg}})
    if (v >= 0.0) c.run.gateway_args.insert(c.run.gateway_args.end(), {flag, fmt::format("{:g}", v)});
  if (c.sim_flags.bus_latency >= 0.0)
    c.run.gateway_args.insert(c.run.gateway_args.end(), {"--bus-latency-ms", fmt::format("{:g}", 1e3 * c.sim_flags.bus_latency)});
  return c.engine == "inproc" ? run_inproc_mode(c, model) : run_dds_mode(c, model);
}
