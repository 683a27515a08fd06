// hexapod_experiment: the paper's incline experiments (Figs. 22-26) through the full DDS stack.
// For each slope x controller it runs real hexapod_gateway (--backend sim --lockstep) and
// hexapod_control processes, records them over DDS, writes per-run CSVs and DIR/summary.csv,
// then calls scripts/plot_experiment.py for the plots and DIR/report.md.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "hexapod/proc/child_process.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/proc/domain_lease.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/core/posture.hpp"
#include "progress.hpp"
#include "hexapod/experiment/run.hpp"
#include "hexapod/service/control.hpp"
#include "hexapod/sim/servo_options.hpp"
#include "hexapod/sim/world_draw.hpp"
#include "hexapod/experiment/study.hpp"

namespace fs = std::filesystem;
using namespace hexapod::experiment;

namespace {

// Exit codes: the services' (hexapod/service/options.hpp).
using namespace hexapod::service::exit_codes;

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string outcome(const RunResult& r) {
  char buf[256];
  if (r.status != RunStatus::kOk) return std::string(to_string(r.status)) + " after " + std::to_string(static_cast<int>(r.wall_s)) + " s";
  const auto& s = r.summary;
  if (s.overturned)
    std::snprintf(buf, sizeof buf, "OVERTURNED at %.1f s (%s), min margin %.1f mm, %u cycles, %.1f s wall", s.overturn_time_s,
                  s.overturn_cause.c_str(), 1e3 * s.min_margin_m, s.cycles, r.wall_s);
  else
    std::snprintf(buf, sizeof buf, "walked %.3f m in %u cycles, min margin %.1f mm, max tilt %.1f deg, %.1f s wall",
                  s.distance_m, s.cycles, 1e3 * s.min_margin_m, s.max_tilt_deg, r.wall_s);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexapod_experiment: runs the paper's incline experiments (stability margin with and without\n"
               "posture control, Figs. 22-26) through real hexapod_gateway --backend sim --lockstep and\n"
               "hexapod_control processes over DDS. Writes DIR/<run>.csv, DIR/summary.csv, plots and\n"
               "DIR/report.md. Exit 0 when every run completed (an overturn is a result), 1 when a process\n"
               "failed, 4 when a run timed out, 64 on a bad command line, 130 when interrupted."};
  std::vector<double> slopes{0, 18, 22, 26};
  std::vector<std::string> controllers{"none", "linear-small", "linear-large", "fuzzy"};
  RunConfig c;
  c.qos_file = hexapod::data_path("qos/hexapod_qos.xml");
  c.robot_file = hexapod::data_path("config/robot.yaml");
  std::string plot_script = hexapod::data_path("scripts/plot_experiment.py");
  std::string python = "/usr/bin/python3";
  bool no_plots = false;
  int jobs = 1;
  int domain = -1;
  bool render_all = false;
  app.add_option("--slopes", slopes, "Incline angles, deg, comma separated")->delimiter(',')->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--controllers", controllers,
                 "none | linear-small | linear-large | fuzzy, comma separated; in-process also "
                 "guard (no compensation, the step 2 guard on) and linear:KPX/KPY/KDX/KDY (custom gains of Eqs. 13-14)")
      ->delimiter(',')->capture_default_str();
  app.add_option("--out", c.out_dir, "Output directory (created; existing run files are overwritten)")->required();
  app.add_option("--duration", c.duration_s, "Simulated seconds per run")->capture_default_str()->check(CLI::Range(0.5, 600.0));
  app.add_option("--slope-direction-deg", c.slope_direction_deg, "Uphill direction from the robot's heading, deg")->capture_default_str();
  app.add_option("--seed", c.seed, "Seed of the simulated IMU noise")->capture_default_str();
  app.add_option("--period-ms", c.period_ms, "Control period, ms")->capture_default_str()->check(CLI::Range(2.0, 100.0));
  app.add_option("--after-overturn", c.after_overturn_s, "Simulated seconds recorded after an overturn before the run ends")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--run-timeout", c.run_timeout_s, "Wall-clock seconds one run may take")->capture_default_str()->check(CLI::Range(5.0, 3600.0));
  app.add_option("--jobs", jobs, "Runs in parallel (each on its own DDS domain)")->capture_default_str()->check(CLI::Range(1, 8));
  app.add_option("--domain", domain, "First DDS domain id (run k uses domain + k); default: a free one per run in 100..229")
      ->check(CLI::Range(0, static_cast<int>(hexapod::dds::kMaxDomainId)));
  app.add_option("--bin-dir", c.bin_dir, "Where hexapod_gateway and hexapod_control are (default: next to this program)");
  app.add_option("--qos", c.qos_file, "QoS profile file")->capture_default_str();
  app.add_option("--profile", c.participant_profile, "Participant profile of every process")->capture_default_str();
  app.add_option("--robot", c.robot_file, "Robot description")->capture_default_str();
  std::string fuzzy_file;
  app.add_option("--fuzzy", fuzzy_file, "In-process: fuzzy rule base (FLL) [default: config/fuzzy_pd.fll]");
  app.add_option("--namespace", c.ros_namespace, "Robot namespace")->capture_default_str();
  app.add_flag("--no-render", [&c](std::int64_t) { c.render = false; }, "Do not render pictures");
  app.add_flag("--mcap", c.mcap, "Also record every topic of each run into <run>.mcap with hexapod_record (--engine dds)");
  // The study (issue: the paper's result with statistics). In-process runs: study.hpp.
  std::string engine = "auto";
  int seeds = 1;
  std::vector<double> directions;
  bool max_slope = false;
  std::vector<double> gain_sweep;
  std::string law;
  hexapod::service::ServoControlFlags servo_flags;
  hexapod::sim::SimOptions sim_flags;  // --bus-latency-ms lands here
  hexapod::experiment::StudyConfig study;
  std::vector<std::string> gaits{"tripod"};
  std::string periodic_target;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
  app.add_option("--engine", engine, "dds: real gateway and control processes; inproc: the same control core, safety "
                                     "filter and simulator in this process (study.hpp); auto: dds for one seed of a "
                                     "plain grid, inproc for --seeds > 1, --max-slope and --gain-sweep")
      ->capture_default_str()->check(CLI::IsMember({"auto", "dds", "inproc"}));
  app.add_option("--gaits", gaits, "In-process: gaits, comma separated (tripod, ripple, wave); each with every "
                                   "controller, labelled \"CONTROLLER GAIT\" when not the tripod")
      ->delimiter(',')->capture_default_str()->check(CLI::IsMember({"tripod", "ripple", "wave"}));
  app.add_option("--periodic-target", periodic_target, "In-process: what ripple and wave centre the COG on: support "
                 "(the feet down at the moment) | stance (all six feet) [default: the robot description's "
                 "gait.periodic_target]")->check(CLI::IsMember({"support", "stance"}));
  auto* vx_opt = app.add_option("--vx", vx, "In-process: walk by body velocity, m/s forward (base_link x); any of --vx "
                                            "--vy --yaw-rate replaces the paper's step straight ahead");
  auto* vy_opt = app.add_option("--vy", vy, "In-process: body velocity to the left, m/s");
  auto* yaw_opt = app.add_option("--yaw-rate", yaw_rate, "In-process: turn rate, rad/s");
  app.add_flag("--footprints", study.footprints, "In-process grid: also DIR/<run>_feet.csv, every foot's world position "
                                                 "and contact each period (scripts/plot_footprints.py draws them)");
  app.add_option("--seeds", seeds, "Seeds 1..N per combination (IMU noise, standing time before WALK); every "
                                   "summary figure then comes with its 95% confidence interval")
      ->capture_default_str()->check(CLI::Range(1, 100));
  std::string world = "nominal", world_ranges_file;
  std::uint64_t first_seed = 1;
  app.add_option("--world", world, "In-process: nominal (the robot description and a flat, even incline) or "
                                   "randomised (each seed draws friction, masses, COM, IMU bias, latency, servo "
                                   "settings, rough ground and a slope error from --world-ranges; every controller "
                                   "gets the same world for a seed)")
      ->capture_default_str()->check(CLI::IsMember({"nominal", "randomised"}));
  app.add_option("--world-ranges", world_ranges_file, "Ranges of a randomised world [default: config/world_ranges.yaml]");
  app.add_option("--first-seed", first_seed, "Seeds run from this one (--seeds of them), e.g. 101 for a tuning set "
                                             "apart from the test set's 1..N")->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--slope-directions", directions, "Uphill directions from the heading, deg, comma separated "
                                                   "[default: --slope-direction-deg]")->delimiter(',');
  app.add_flag("--max-slope", max_slope, "Per controller and direction the steepest slope climbed (not overturned, "
                                         "gait never held, at least --min-cycles cycles), by bisection: DIR/max_slope.csv");
  app.add_option("--gain-sweep", gain_sweep, "Adds linear controllers with the small gain set scaled by each factor "
                                             "(comma separated) to --controllers")->delimiter(',');
  app.add_option("--posture-law", law, "integrating | positional [default: the robot description's]")
      ->check(CLI::IsMember({"integrating", "positional"}));
  double stance_height = -1.0;
  std::string compensation;
  app.add_option("--stance-height", stance_height, "In-process: chest centre above the foot plane, m [default: the "
                                                   "robot description's gait.stance_height]")->check(CLI::Range(0.05, 0.2));
  app.add_option("--compensation", compensation, "In-process: leg_angles (the paper's mapping) | body_shift "
                                                 "[default: the robot description's compensation.mode]")
      ->check(CLI::IsMember({"leg_angles", "body_shift"}));
  hexapod::service::add_servo_control_options(app, servo_flags, sim_flags);
  app.add_option("--min-cycles", study.min_cycles, "Cycles a run must complete to count as climbed")->capture_default_str();
  app.add_option("--min-progress", study.min_progress, "Share of the gait's own advance (1.5 step lengths a cycle) the "
                                                       "body must make to count as climbed")->capture_default_str()->check(CLI::Range(0.0, 2.0));
  app.add_option("--max-slope-hi", study.max_slope_hi, "Upper end of the bisection, deg")->capture_default_str()
      ->check(CLI::Range(1.0, 60.0));
  app.add_option("--max-start-delay", study.max_start_delay_s, "In-process: WALK after a seeded standing time of "
                                                             "0..S seconds")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--csv-every", study.csv_every, "In-process grid: keep every Nth period in the per-run CSVs (0: write none)")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  app.add_option("--resolution", study.resolution_deg, "Bisection resolution, deg")->capture_default_str()
      ->check(CLI::Range(0.05, 10.0));
  app.add_flag("--render-all", render_all, "A picture of every run (default: one per slope, of the last controller)");
  app.add_flag("--no-plots", no_plots, "Do not run the plot script (CSV files only)");
  app.add_option("--plot-script", plot_script, "Plot and report script")->capture_default_str();
  app.add_option("--python", python, "Python with matplotlib")->capture_default_str();
  app.add_option("--log-level", c.log_level, "Log level of the services")->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  const bool by_velocity = vx_opt->count() + vy_opt->count() + yaw_opt->count() > 0;
  const bool guard = std::find(controllers.begin(), controllers.end(), "guard") != controllers.end();
  const bool other_walk = by_velocity || gaits.size() != 1 || gaits.front() != "tripod" || world != "nominal" ||
                          first_seed != 1 || guard;
  if (engine == "auto") engine = (seeds > 1 || max_slope || !gain_sweep.empty() || other_walk) ? "inproc" : "dds";
  if (engine == "inproc" || max_slope || seeds > 1 || !gain_sweep.empty() || other_walk) {
    if (engine == "dds") {  // a study is hundreds of runs: processes and discovery would dominate
      std::fprintf(stderr, "hexapod_experiment: --seeds > 1, --max-slope, --gain-sweep, --gaits, --vx/--vy/--yaw-rate, "
                           "--world randomised and --first-seed run in-process (--engine inproc)\n");
      return kExitUsage;
    }
  } else {
    for (const auto& k : controllers)
      if (k != "none" && k != "linear-small" && k != "linear-large" && k != "fuzzy") {
        std::fprintf(stderr, "hexapod_experiment: --engine dds takes none, linear-small, linear-large, fuzzy (not %s)\n", k.c_str());
        return kExitUsage;
      }
  }
  if (slopes.empty() || controllers.empty()) {
    std::fprintf(stderr, "hexapod_experiment: --slopes and --controllers need at least one value each\n");
    return kExitUsage;
  }
  if (c.bin_dir.empty()) c.bin_dir = self_dir();
  for (const char* exe : {"hexapod_gateway", "hexapod_control"}) {
    const std::string p = c.bin_dir + "/" + exe;
    if (::access(p.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "hexapod_experiment: %s not found or not executable (use --bin-dir)\n", p.c_str());
      return kExitConfig;
    }
  }
  if (!no_plots && (::access(plot_script.c_str(), R_OK) != 0 || ::access(python.c_str(), X_OK) != 0)) {
    std::fprintf(stderr, "hexapod_experiment: cannot run %s with %s (use --plot-script / --python, or --no-plots)\n",
                 plot_script.c_str(), python.c_str());
    return kExitConfig;
  }
  hexapod::RobotModel model;
  try {
    model = hexapod::load_robot_model(c.robot_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
    return kExitConfig;
  }
  std::error_code ec;
  fs::create_directories(c.out_dir, ec);
  if (ec || !fs::is_directory(c.out_dir)) {
    std::fprintf(stderr, "hexapod_experiment: cannot create output directory %s: %s\n", c.out_dir.c_str(), ec.message().c_str());
    return kExitConfig;
  }
  c.out_dir = fs::absolute(c.out_dir).string();
  spdlog::set_level(spdlog::level::err);  // the recorder's deadline notes would break the bar
  if (directions.empty()) directions.push_back(c.slope_direction_deg);
  c.posture_law = law;
  for (const auto& [flag, v] : {std::pair<const char*, double>{"--compliance-margin", servo_flags.compliance_margin},
                                {"--compliance-slope", servo_flags.compliance_slope}, {"--punch", servo_flags.punch},
                                {"--torque-limit", servo_flags.torque_limit}, {"--backlash-deg", servo_flags.backlash_deg}})
    if (v >= 0.0) c.gateway_args.insert(c.gateway_args.end(), {flag, fmt::format("{:g}", v)});
  if (sim_flags.bus_latency >= 0.0)
    c.gateway_args.insert(c.gateway_args.end(), {"--bus-latency-ms", fmt::format("{:g}", 1e3 * sim_flags.bus_latency)});
  if (engine == "dds" && (stance_height > 0.0 || !compensation.empty())) {
    std::fprintf(stderr, "hexapod_experiment: --stance-height and --compensation are in-process options "
                         "(with --engine dds, edit the robot description given with --robot)\n");
    return kExitUsage;
  }
  if (engine == "inproc" && c.mcap) {
    std::fprintf(stderr, "hexapod_experiment: --mcap records the DDS topics of --engine dds runs; in-process runs have none\n");
    return kExitUsage;
  }
  if (engine == "inproc") {
    if (stance_height > 0.0) model.gait.stance_height = stance_height;
    if (!periodic_target.empty())
      model.gait.periodic_target = periodic_target == "stance" ? hexapod::PeriodicTarget::kStance : hexapod::PeriodicTarget::kSupport;
    if (!compensation.empty())
      model.compensation.mode = compensation == "leg_angles" ? hexapod::CompensationMode::kLegAngles : hexapod::CompensationMode::kBodyShift;
    try {
      hexapod::validate(model);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
      return kExitConfig;
    }
    hexapod::PostureOptions base;
    base.law_override = true;
    base.law = model.compensation.law;
    if (!law.empty()) hexapod::parse_posture_law(law.c_str(), base.law);
    std::vector<hexapod::experiment::ControllerSpec> specs;
    for (const auto& k : controllers) {
      hexapod::experiment::ControllerSpec spec;
      if (const std::string why = hexapod::experiment::parse_controller_spec(k, base, spec); !why.empty()) {
        std::fprintf(stderr, "hexapod_experiment: %s\n", why.c_str());
        return kExitUsage;
      }
      specs.push_back(spec);
    }
    for (double f : gain_sweep) {
      const hexapod::PdGains& g = hexapod::kLinearSmallGains;
      char text[96];
      std::snprintf(text, sizeof text, "linear:%g/%g/%g/%g", f * g.K_p_x, f * g.K_p_y, f * g.K_d_x, f * g.K_d_y);
      hexapod::experiment::ControllerSpec spec;
      hexapod::experiment::parse_controller_spec(text, base, spec);
      specs.push_back(spec);
    }
    {  // every controller in every gait
      std::vector<hexapod::experiment::ControllerSpec> all;
      for (const std::string& g : gaits)
        for (auto spec : specs) {
          spec.gait = g == "ripple" ? hexapod::GaitKind::kRipple : g == "wave" ? hexapod::GaitKind::kWave : hexapod::GaitKind::kTripod;
          if (spec.gait != hexapod::GaitKind::kTripod) spec.label += " " + g;
          all.push_back(spec);
        }
      specs = all;
    }
    study.by_velocity = by_velocity;
    study.twist = {vx, vy, yaw_rate};
    study.out_dir = c.out_dir;
    study.jobs = jobs;
    study.duration_s = c.duration_s;
    study.period_s = 1e-3 * c.period_ms;
    study.bus_latency_s = sim_flags.bus_latency;
    try {
      study.servo_control = hexapod::service::servo_control(c.robot_file, servo_flags);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
      return kExitConfig;
    }
    study.seeds.clear();
    for (int k = 0; k < seeds; ++k) study.seeds.push_back(first_seed + static_cast<std::uint64_t>(k));
    study.randomised = world == "randomised";
    if (study.randomised) {
      try {
        study.world_ranges = hexapod::sim::load_world_ranges(
            world_ranges_file.empty() ? hexapod::data_path("config/world_ranges.yaml") : world_ranges_file);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
        return kExitConfig;
      }
    }
    std::unique_ptr<hexapod::GainSchedule> fuzzy;
    try {
      fuzzy = hexapod::service::load_fuzzy_schedule(fuzzy_file.empty() ? hexapod::data_path("config/fuzzy_pd.fll") : fuzzy_file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
      return kExitConfig;
    }
    std::atomic<bool> cancel{false};
    hexapod::dds::SignalWatcher signals([&](int) { cancel = true; });
    const auto t0 = std::chrono::steady_clock::now();
    auto line = [&](std::size_t done, std::size_t total, const hexapod::experiment::RunRecord& r) {
      const auto& s = r.summary;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!r.error.empty())
        std::fprintf(stderr, "[%zu/%zu %.0f s] %g deg dir %g %s seed %llu: FAILED: %s\n", done, total, el, r.spec.slope_deg,
                     r.spec.direction_deg, r.spec.controller_label.c_str(), static_cast<unsigned long long>(r.spec.seed),
                     r.error.c_str());
      else
        std::fprintf(stderr, "[%zu/%zu %.0f s] %g deg dir %g %s seed %llu: %s, %u cycles, true min margin %.1f mm, %.2f s wall\n",
                     done, total, el, r.spec.slope_deg, r.spec.direction_deg, r.spec.controller_label.c_str(),
                     static_cast<unsigned long long>(r.spec.seed),
                     s.overturned ? "OVERTURNED" : s.held ? "held (fault)" : r.climbed ? "climbed" : "too few cycles", s.cycles,
                     1e3 * s.true_min_margin_m, r.wall_s);
    };
    std::vector<hexapod::experiment::RunRecord> runs;
    if (max_slope) {
      const auto results = hexapod::experiment::run_max_slope(model, fuzzy.get(), directions, specs, study, cancel, line, runs);
      hexapod::experiment::write_max_slope_csv(c.out_dir + "/max_slope.csv", results);
      for (const auto& r : results)
        std::fprintf(stderr, "max slope %s (%s) dir %g: %.1f deg [%.1f, %.1f]%s\n", r.controller.c_str(), r.posture_law.c_str(),
                     r.direction_deg, r.mean, r.ci_low, r.ci_high, r.censored ? " (some seed climbed the upper end)" : "");
    } else {
      runs = hexapod::experiment::run_grid(model, fuzzy.get(), slopes, directions, specs, study, cancel, line);
    }
    hexapod::experiment::write_runs_csv(c.out_dir + "/runs.csv", runs);
    if (!max_slope) hexapod::experiment::write_summary_ci_csv(c.out_dir + "/summary_ci.csv", runs);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json meta;
    meta["engine"] = "inproc";
    meta["mode"] = max_slope ? "max_slope" : "grid";
    meta["gaits"] = gaits;
    meta["periodic_target"] = model.gait.periodic_target == hexapod::PeriodicTarget::kStance ? "stance" : "support";
    if (by_velocity) meta["twist"] = {{"vx_m_s", vx}, {"vy_m_s", vy}, {"yaw_rate_rad_s", yaw_rate}};
    meta["command"] = [&] {
      std::string s;
      for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
      return s;
    }();
    meta["seeds"] = seeds;
    meta["first_seed"] = first_seed;
    meta["world"] = world;
    if (study.randomised)
      meta["world_ranges"] = world_ranges_file.empty() ? hexapod::data_path("config/world_ranges.yaml") : world_ranges_file;
    meta["duration_s"] = c.duration_s;
    meta["period_ms"] = c.period_ms;
    meta["bus_latency_ms"] = sim_flags.bus_latency < 0.0 ? c.period_ms : 1e3 * sim_flags.bus_latency;
    const auto& t28 = study.servo_control.rx28.table;
    meta["servo"] = {{"compliance_margin", t28.cw_compliance_margin}, {"compliance_slope", t28.cw_compliance_slope},
                     {"punch", t28.punch}, {"torque_limit", t28.torque_limit}, {"backlash_deg", study.servo_control.rx28.backlash_deg}};
    meta["min_cycles"] = study.min_cycles;
    meta["min_progress"] = study.min_progress;
    meta["resolution_deg"] = study.max_slope_hi / std::pow(2.0, std::ceil(std::log2(study.max_slope_hi / study.resolution_deg)));
    meta["posture_law"] = hexapod::to_string(base.law);
    meta["compensation_mode"] = model.compensation.mode == hexapod::CompensationMode::kBodyShift ? "body_shift" : "leg_angles";
    meta["stance_height_m"] = model.gait.stance_height;
    meta["robot_file"] = c.robot_file;
    meta["runs"] = runs.size();
    meta["wall_s"] = wall;
    std::ofstream(c.out_dir + "/experiment.json") << meta.dump(2) << '\n';
    std::size_t failed = 0;
    for (const auto& r : runs) failed += r.error.empty() ? 0 : 1;
    std::fprintf(stderr, "%zu runs (%zu failed) in %.1f s wall; %s/%s\n", runs.size(), failed, wall, c.out_dir.c_str(),
                 max_slope ? "max_slope.csv" : "summary_ci.csv");
    if (cancel.load()) return kExitInterrupted;
    if (!no_plots) {
      hexapod::proc::ChildProcess plot({python, plot_script, c.out_dir}, {}, c.out_dir + "/plot.log");
      const auto prc = plot.wait(std::chrono::minutes(5));
      if (!prc || *prc != 0) {
        std::fprintf(stderr, "hexapod_experiment: %s failed (log %s):\n%s", plot_script.c_str(), plot.log_path().c_str(),
                     plot.log_tail(12).c_str());
        return kExitFailure;
      }
      std::fprintf(stderr, "report: %s/report.md\n", c.out_dir.c_str());
    }
    return failed > 0 ? kExitFailure : kExitOk;
  }

  std::vector<RunSpec> specs;
  // One picture per slope, of the last controller listed (by default fuzzy): rendering costs
  // about 1.5 s a run; --render-all pictures every run.
  for (double s : slopes)
    for (const auto& k : controllers) specs.push_back({s, k, render_all || k == controllers.back()});
  // Without --domain every run leases a domain no other leasing process (a test, another runner)
  // uses; with it, run k uses domain + k.
  std::vector<std::uint32_t> domains(specs.size());
  std::vector<hexapod::proc::DomainLease> leases;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (domain >= 0) {
      domains[k] = static_cast<std::uint32_t>((static_cast<std::size_t>(domain) + k) % (hexapod::dds::kMaxDomainId + 1));
    } else {
      leases.emplace_back(100, 229);
      domains[k] = leases.back().id();
    }
  }
  auto domain_of = [&](std::size_t k) { return domains[k]; };

  std::atomic<bool> cancel{false};
  hexapod::dds::SignalWatcher signals([&](int) { cancel = true; });
  // No real-time priority here or in the services: lockstep runs are paced by their messages. With
  // the services at SCHED_FIFO and the recorders at SCHED_OTHER, a loaded machine starved the
  // recorders (up to 45 % of a run's rows lost beside two busy loops); with the recorders at 48,
  // two runs at once kept both cores busy at 48-50 and one recorder got nothing (ctest -j2).
  Progress progress(stderr, specs.size(), c.duration_s);
  std::vector<RunResult> results(specs.size());
  std::atomic<std::size_t> next{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t k; (k = next++) < specs.size() && !cancel.load();) {
      char label[96];
      std::snprintf(label, sizeof label, "%g deg, %s", specs[k].slope_deg, specs[k].controller.c_str());
      progress.started(k, label);
      results[k] = run_one(specs[k], c, model, domain_of(k), cancel, [&](double t) { progress.advanced(t); });
      progress.finished(k, label, outcome(results[k]));
      if (results[k].status != RunStatus::kOk && results[k].status != RunStatus::kCancelled)
        std::fprintf(stderr, "  %s\n", results[k].error.c_str());
    }
  };
  std::vector<std::thread> workers;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(specs.size())); ++j) workers.emplace_back(worker);
  for (auto& w : workers) w.join();
  progress.done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // summary.csv and the run metadata the report script reads.
  int rc = kExitOk;
  double sim_total = 0.0;
  {
    std::ofstream sum(c.out_dir + "/summary.csv");
    write_summary_header(sum);
    nlohmann::json meta;
    meta["command"] = [&] {
      std::string s;
      for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
      return s;
    }();
    meta["duration_s"] = c.duration_s;
    meta["period_ms"] = c.period_ms;
    meta["seed"] = c.seed;
    meta["slope_direction_deg"] = c.slope_direction_deg;
    meta["after_overturn_s"] = c.after_overturn_s;
    meta["jobs"] = jobs;
    meta["robot_file"] = c.robot_file;
    meta["gait"] = {{"stance_height_m", model.gait.stance_height}, {"stance_radius_m", model.gait.stance_radius},
                    {"step_length_m", model.gait.step_length}, {"step_height_m", model.gait.step_height},
                    {"period_s", model.gait.period}, {"epsilon_m", model.gait.epsilon}};
    meta["margin_window"] = "walking phases (STEP_2..STEP_4) after the first complete gait cycle, up to the overturn";
    for (std::size_t k = 0; k < specs.size(); ++k) {
      const auto& r = results[k];
      if (r.status == RunStatus::kOk) write_summary_line(sum, r.summary);
      sim_total += r.sim_s;
      nlohmann::json j{{"slope_deg", specs[k].slope_deg}, {"controller", specs[k].controller}, {"status", to_string(r.status)},
                       {"wall_s", r.wall_s}, {"sim_s", r.sim_s}, {"csv", fs::path(r.csv_path).filename().string()},
                       {"png", r.png_path.empty() ? "" : fs::path(r.png_path).filename().string()},
                       {"domain", domain_of(k)}};
      if (r.status == RunStatus::kOk) {
        j["overturned"] = r.summary.overturned;
        j["overturn_time_s"] = std::isfinite(r.summary.overturn_time_s) ? nlohmann::json(r.summary.overturn_time_s) : nlohmann::json();
        j["overturn_cause"] = r.summary.overturn_cause;
        j["margin_samples"] = r.summary.margin_samples;
        j["walk_restarted_at_s"] = r.restarted_at_s >= 0.0 ? nlohmann::json(r.restarted_at_s) : nlohmann::json();
        j["rows"] = r.summary.rows;
        j["rows_missing_imu"] = r.summary.rows_missing_imu;
        j["rows_missing_truth"] = r.summary.rows_missing_truth;
      } else {
        j["error"] = r.error;
      }
      meta["runs"].push_back(j);
      if (r.status == RunStatus::kCancelled) rc = std::max<int>(rc, kExitInterrupted);
      else if (r.status == RunStatus::kTimedOut && rc != kExitInterrupted) rc = kExitTimeout;
      else if (r.status == RunStatus::kFailed && rc == kExitOk) rc = kExitFailure;
    }
    if (cancel.load()) rc = kExitInterrupted;
    std::vector<hexapod::experiment::RunRecord> records;
    for (std::size_t k = 0; k < specs.size(); ++k)
      if (results[k].status == RunStatus::kOk) {
        hexapod::experiment::RunRecord r;
        r.spec.slope_deg = specs[k].slope_deg;
        r.spec.direction_deg = c.slope_direction_deg;
        r.spec.controller_label = specs[k].controller;
        r.spec.seed = c.seed;
        r.summary = results[k].summary;
        r.climbed = hexapod::experiment::climbed(r.summary, study.min_cycles, study.min_progress,
                                                 1.5 * model.gait.step_length);  // the DDS engine walks the paper's tripod
        records.push_back(r);
      }
    hexapod::experiment::write_summary_ci_csv(c.out_dir + "/summary_ci.csv", records);
    meta["engine"] = "dds";
    meta["wall_s"] = wall;
    meta["sim_s_total"] = sim_total;
    std::ofstream(c.out_dir + "/experiment.json") << meta.dump(2) << '\n';
    if (!sum) {
      std::fprintf(stderr, "hexapod_experiment: cannot write %s/summary.csv\n", c.out_dir.c_str());
      return kExitFailure;
    }
  }
  std::fprintf(stderr, "%zu runs, %.1f s simulated in %.1f s wall (%.1fx real time); summary: %s/summary.csv\n",
               specs.size(), sim_total, wall, wall > 0 ? sim_total / wall : 0.0, c.out_dir.c_str());

  if (!no_plots && !cancel.load()) {
    try {
      hexapod::proc::ChildProcess plot({python, plot_script, c.out_dir}, {}, c.out_dir + "/plot.log");
      const auto prc = plot.wait(std::chrono::minutes(5));
      if (!prc || *prc != 0) {
        std::fprintf(stderr, "hexapod_experiment: %s failed (log %s):\n%s", plot_script.c_str(), plot.log_path().c_str(),
                     plot.log_tail(12).c_str());
        if (!prc) plot.terminate(std::chrono::milliseconds(1000));
        return rc == kExitOk ? kExitFailure : rc;
      }
      std::fprintf(stderr, "report: %s/report.md\n", c.out_dir.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
      return rc == kExitOk ? kExitFailure : rc;
    }
  }
  return rc;
}
