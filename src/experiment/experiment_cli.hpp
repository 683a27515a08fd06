// hexapod_experiment's command line: every option's value, the option groups that fill them, the
// checks between options, and the two modes they choose (experiment_main.cpp dispatches).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hexapod/core/model.hpp"
#include "hexapod/experiment/run.hpp"
#include "hexapod/experiment/study.hpp"
#include "hexapod/service/servo_options.hpp"
#include "hexapod/sim/sim_backend.hpp"

namespace hexapod::experiment {

struct Cli {
  // What runs, and how (both engines).
  std::vector<double> slopes{0, 18, 22, 26};
  std::vector<std::string> controllers{"none", "linear-small", "linear-large", "fuzzy"};
  RunConfig run;  // the DDS engine's, and the values both share (out_dir, duration, period, robot, ...)
  int jobs = 1;
  int domain = -1;
  std::string engine = "auto";  // resolved by check(): dds or inproc
  std::string law;              // --posture-law
  service::ServoControlFlags servo_flags;
  sim::SimOptions sim_flags;    // --bus-latency-ms lands here
  // Outputs.
  std::string plot_script, python = "/usr/bin/python3";
  bool no_plots = false, render_all = false;
  // The in-process study (study.hpp).
  StudyConfig study;
  std::string fuzzy_file;
  int seeds = 1;
  std::uint64_t first_seed = 1;
  std::vector<double> directions;
  bool max_slope = false;
  std::vector<double> gain_sweep;
  std::vector<std::string> gaits{"tripod"};
  std::string periodic_target;
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
  bool by_velocity = false;     // any of --vx --vy --yaw-rate given
  std::string world = "randomised", world_ranges_file;  // the study's default (issue 24)
  double stance_height = -1.0;
  std::string compensation;
  std::string command;          // the command line, for experiment.json
};

void add_run_options(CLI::App& app, Cli& c);     // slopes, controllers, engine, processes, files
void add_study_options(CLI::App& app, Cli& c);   // seeds, worlds, gaits, task, bisection, posture law
void add_output_options(CLI::App& app, Cli& c);  // pictures, plots, log level

// After parsing: resolves the engine and checks the options against each other and the files.
// Returns -1 when the run can go on, else the exit code (a message is printed).
int check(const CLI::App& app, Cli& c);

// The modes, once the robot description is loaded and DIR exists. They return the exit code.
int run_inproc_mode(Cli& c, RobotModel& model);
int run_dds_mode(Cli& c, const RobotModel& model);
// scripts/plot_experiment.py on DIR (unless --no-plots); rc: the mode's exit code so far.
int run_plots(const Cli& c, int rc);

}  // namespace hexapod::experiment
