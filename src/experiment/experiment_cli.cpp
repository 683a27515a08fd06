#include "experiment_cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "hexapod/dds/domain.hpp"
#include "hexapod/service/options.hpp"

namespace hexapod::experiment {
namespace {

using namespace service::exit_codes;

std::string self_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace

void add_run_options(CLI::App& app, Cli& c) {
  RunConfig& r = c.run;
  app.add_option("--slopes", c.slopes, "Incline angles, deg, comma separated")->delimiter(',')->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--controllers", c.controllers,
                 "none | linear-small | linear-large | fuzzy, comma separated; in-process also "
                 "guard (no compensation, the step 2 guard on) and linear:KPX/KPY/KDX/KDY (custom gains of Eqs. 13-14)")
      ->delimiter(',')->capture_default_str();
  app.add_option("--out", r.out_dir, "Output directory (created; existing run files are overwritten)")->required();
  app.add_option("--duration", r.duration_s, "Simulated seconds per run")->capture_default_str()->check(CLI::Range(0.5, 600.0));
  app.add_option("--slope-direction-deg", r.slope_direction_deg, "Uphill direction from the robot's heading, deg")->capture_default_str();
  app.add_option("--seed", r.seed, "Seed of the simulated IMU noise (and, randomised, of the world)")->capture_default_str();
  app.add_option("--period-ms", r.period_ms, "Control period, ms")->capture_default_str()->check(CLI::Range(2.0, 100.0));
  app.add_option("--after-overturn", r.after_overturn_s, "Simulated seconds recorded after an overturn before the run ends")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--run-timeout", r.run_timeout_s, "Wall-clock seconds one run may take")->capture_default_str()->check(CLI::Range(5.0, 3600.0));
  app.add_option("--jobs", c.jobs, "Runs in parallel (each on its own DDS domain)")->capture_default_str()->check(CLI::Range(1, 8));
  app.add_option("--domain", c.domain, "First DDS domain id (run k uses domain + k); default: a free one per run in 1..100")
      ->check(CLI::Range(0, static_cast<int>(dds::kMaxDomainId)));
  app.add_option("--bin-dir", r.bin_dir, "Where hexapod_gateway and hexapod_control are (default: next to this program)");
  app.add_option("--qos", r.qos_file, "QoS profile file")->capture_default_str();
  app.add_option("--profile", r.participant_profile, "Participant profile of every process")->capture_default_str();
  app.add_option("--robot", r.robot_file, "Robot description")->capture_default_str();
  app.add_option("--namespace", r.ros_namespace, "Robot namespace")->capture_default_str();
  app.add_flag("--mcap", r.mcap, "Also record every topic of each run into <run>.mcap with hexapod_record (--engine dds)");
  app.add_option("--engine", c.engine, "dds: real gateway and control processes; inproc: the same policy (supervisor) and "
                                       "simulator in this process (study.hpp); auto: dds for one seed of a plain grid, "
                                       "inproc for --seeds > 1, --max-slope and --gain-sweep")
      ->capture_default_str()->check(CLI::IsMember({"auto", "dds", "inproc"}));
  app.add_option("--posture-law", c.law, "integrating | positional | incremental (theta_c += delta_theta each tick, deg) "
                                         "[default: the robot description's]")
      ->check(CLI::IsMember({"integrating", "positional", "incremental"}));
  service::add_servo_control_options(app, c.servo_flags, c.sim_flags.bus_latency);
  app.add_option("--world", c.world, "nominal (the robot description and a flat, even incline) or "
                                     "randomised (each seed draws friction, masses, COM, IMU bias, latency, servo "
                                     "settings, rough ground and a slope error from --world-ranges; every controller "
                                     "gets the same world for a seed)")
      ->capture_default_str()->check(CLI::IsMember({"nominal", "randomised"}));
  app.add_option("--world-ranges", c.world_ranges_file, "Ranges of a randomised world [default: config/world_ranges.yaml]");
  app.add_option("--task", c.study.task_m, "The fixed task, m along the heading: climbed when the body walks this far "
                                           "within --duration without an overturn or a hold of its gait (in-process the "
                                           "run ends there; through the processes it lasts --duration). 0: no task, the "
                                           "--min-cycles rule")
      ->capture_default_str()->check(CLI::Range(0.0, 20.0));
}

void add_study_options(CLI::App& app, Cli& c) {
  StudyConfig& s = c.study;
  app.add_option("--fuzzy", c.fuzzy_file, "In-process: fuzzy rule base (FLL) [default: config/fuzzy_pd.fll]");
  app.add_option("--gaits", c.gaits, "In-process: gaits, comma separated (tripod, ripple, wave); each with every "
                                     "controller, labelled \"CONTROLLER GAIT\" when not the tripod")
      ->delimiter(',')->capture_default_str()->check(CLI::IsMember({"tripod", "ripple", "wave"}));
  app.add_option("--periodic-target", c.periodic_target, "In-process: what ripple and wave centre the COG on: support "
                 "(the feet down at the moment) | stance (all six feet) [default: the robot description's "
                 "gait.periodic_target]")->check(CLI::IsMember({"support", "stance"}));
  app.add_option("--vx", c.vx, "In-process: walk by body velocity, m/s forward (base_link x); any of --vx "
                               "--vy --yaw-rate replaces the paper's step straight ahead");
  app.add_option("--vy", c.vy, "In-process: body velocity to the left, m/s");
  app.add_option("--yaw-rate", c.yaw_rate, "In-process: turn rate, rad/s");
  app.add_flag("--footprints", s.footprints, "In-process grid: also DIR/<run>_feet.csv, every foot's world position "
                                             "and contact each period (scripts/plot_footprints.py draws them)");
  app.add_option("--seeds", c.seeds, "Seeds 1..N per combination (IMU noise, standing time before WALK, randomised: "
                                     "the world); every summary figure then comes with its 95% confidence interval")
      ->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--first-seed", c.first_seed, "Seeds run from this one (--seeds of them), e.g. 101 for a tuning set "
                                               "apart from the test set's 1..N")->capture_default_str()->check(CLI::Range(1, 1000000));
  app.add_option("--slope-directions", c.directions, "Uphill directions from the heading, deg, comma separated "
                                                     "[default: --slope-direction-deg]")->delimiter(',');
  app.add_flag("--max-slope", c.max_slope, "Per controller and direction the steepest slope climbed (not overturned, "
                                           "gait never held, at least --min-cycles cycles), by bisection: DIR/max_slope.csv");
  app.add_option("--gain-sweep", c.gain_sweep, "Adds linear controllers with the small gain set scaled by each factor "
                                               "(comma separated) to --controllers")->delimiter(',');
  app.add_option("--stance-height", c.stance_height, "In-process: chest centre above the foot plane, m [default: the "
                                                     "robot description's gait.stance_height]")->check(CLI::Range(0.05, 0.2));
  app.add_option("--compensation", c.compensation, "In-process: leg_angles (the paper's mapping) | body_shift "
                                                   "[default: the robot description's compensation.mode]")
      ->check(CLI::IsMember({"leg_angles", "body_shift"}));
  app.add_option("--min-cycles", s.min_cycles, "Cycles a run must complete to count as climbed")->capture_default_str();
  app.add_option("--min-progress", s.min_progress, "Share of the gait's own advance (1.5 step lengths a cycle) the "
                                                   "body must make to count as climbed")->capture_default_str()->check(CLI::Range(0.0, 2.0));
  app.add_option("--max-slope-hi", s.max_slope_hi, "Upper end of the bisection, deg")->capture_default_str()
      ->check(CLI::Range(1.0, 60.0));
  app.add_option("--max-start-delay", s.max_start_delay_s, "In-process: WALK after a seeded standing time of "
                                                         "0..S seconds")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--csv-every", s.csv_every, "In-process grid: keep every Nth period in the per-run CSVs (0: write none)")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  app.add_option("--resolution", s.resolution_deg, "Bisection resolution, deg")->capture_default_str()
      ->check(CLI::Range(0.05, 10.0));
}

void add_output_options(CLI::App& app, Cli& c) {
  app.add_flag("--no-render", [&c](std::int64_t) { c.run.render = false; }, "Do not render pictures");
  app.add_flag("--render-all", c.render_all, "A picture of every run (default: one per slope, of the last controller)");
  app.add_flag("--no-plots", c.no_plots, "Do not run the plot script (CSV files only)");
  app.add_option("--plot-script", c.plot_script, "Plot and report script")->capture_default_str();
  app.add_option("--python", c.python, "Python with matplotlib")->capture_default_str();
  app.add_option("--log-level", c.run.log_level, "Log level of the services")->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
}

int check(const CLI::App& app, Cli& c) {
  c.by_velocity = app.count("--vx") + app.count("--vy") + app.count("--yaw-rate") > 0;
  const bool guard = std::find(c.controllers.begin(), c.controllers.end(), "guard") != c.controllers.end();
  const bool other_walk = c.by_velocity || c.gaits.size() != 1 || c.gaits.front() != "tripod" || c.first_seed != 1 || guard;
  const bool study = c.seeds > 1 || c.max_slope || !c.gain_sweep.empty() || other_walk;
  if (c.engine == "auto") c.engine = study ? "inproc" : "dds";
  if (c.engine == "dds" && study) {  // a study is hundreds of runs: processes and discovery would dominate
    std::fprintf(stderr, "hexapod_experiment: --seeds > 1, --max-slope, --gain-sweep, --gaits, --vx/--vy/--yaw-rate, "
                         "--first-seed and guard run in-process (--engine inproc)\n");
    return kExitUsage;
  }
  if (c.engine == "dds")
    for (const auto& k : c.controllers)
      if (k != "none" && k != "linear-small" && k != "linear-large" && k != "fuzzy") {
        std::fprintf(stderr, "hexapod_experiment: --engine dds takes none, linear-small, linear-large, fuzzy (not %s)\n", k.c_str());
        return kExitUsage;
      }
  if (c.slopes.empty() || c.controllers.empty()) {
    std::fprintf(stderr, "hexapod_experiment: --slopes and --controllers need at least one value each\n");
    return kExitUsage;
  }
  if (c.engine == "dds" && (c.stance_height > 0.0 || !c.compensation.empty())) {
    std::fprintf(stderr, "hexapod_experiment: --stance-height and --compensation are in-process options "
                         "(with --engine dds, edit the robot description given with --robot)\n");
    return kExitUsage;
  }
  if (c.engine == "inproc" && c.run.mcap) {
    std::fprintf(stderr, "hexapod_experiment: --mcap records the DDS topics of --engine dds runs; in-process runs have none\n");
    return kExitUsage;
  }
  if (c.run.bin_dir.empty()) c.run.bin_dir = self_dir();
  for (const char* exe : {"hexapod_gateway", "hexapod_control"}) {
    const std::string p = c.run.bin_dir + "/" + exe;
    if (::access(p.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "hexapod_experiment: %s not found or not executable (use --bin-dir)\n", p.c_str());
      return kExitConfig;
    }
  }
  if (!c.no_plots && (::access(c.plot_script.c_str(), R_OK) != 0 || ::access(c.python.c_str(), X_OK) != 0)) {
    std::fprintf(stderr, "hexapod_experiment: cannot run %s with %s (use --plot-script / --python, or --no-plots)\n",
                 c.plot_script.c_str(), c.python.c_str());
    return kExitConfig;
  }
  return -1;
}

}  // namespace hexapod::experiment
