// The study's modes of hexapod_experiment, run in-process (inproc.hpp) on a pool of threads:
//   grid       slopes x directions x controllers x seeds; every run's summary, then per group
//              the mean and 95% CI over seeds (summary_ci.csv)
//   max slope  per controller, direction and seed the steepest slope climbed, by bisection to
//              the resolution; then per controller and direction the mean and 95% CI over seeds
// A slope counts as climbed when the run neither overturned nor held its gait on a fault (the
// step 2 guard timing out), completed at least min_cycles gait cycles, and the body advanced at
// least min_progress of the gait's own advance (tripod and ripple 1.5 step lengths a cycle, wave
// 1.2; by velocity its speed times the period), so
// that a robot sliding back down while its legs cycle has not climbed. Bisection assumes that
// what is climbed at one slope is climbed at every gentler one; runs.csv keeps every run, so a
// violation can be seen.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "inproc.hpp"
#include "hexapod/sim/world_draw.hpp"
#include "record.hpp"

namespace hexapod::experiment {

struct ControllerSpec {
  std::string label;  // none, linear-small, linear-large, fuzzy, linear:KPX/KPY/KDX/KDY
  ControllerMode mode = ControllerMode::kNone;
  PostureOptions posture;
  GaitKind gait = GaitKind::kTripod;  // a gait other than the tripod is named in the label: "fuzzy ripple"
  bool guard_only = false;            // "guard": no compensation, the step 2 guard on
};

// Parses a controller name, "guard" (no compensation, the step 2 guard on: the baseline that
// isolates the guard) or "linear:KPX/KPY/KDX/KDY" (custom gains, Eqs. 13-14 units). The
// posture law applies to all of them. Returns the reason on failure, empty on success.
std::string parse_controller_spec(const std::string& text, const PostureOptions& base, ControllerSpec& out);

struct StudyConfig {
  std::string out_dir;
  std::vector<std::uint64_t> seeds{1};
  int jobs = 2;
  double duration_s = 16.0;        // simulated per run; with a task, its time limit
  double task_m = 0.0;             // > 0: climbed means the fixed task done (task_done), not the cycles rule
  double period_s = 0.02;
  double bus_latency_s = -1.0;
  servo::ServoControl servo_control;
  std::uint32_t min_cycles = 3;
  double min_progress = 0.5;
  double max_slope_hi = 40.0;    // deg, upper end of the bisection (tried first)
  double resolution_deg = 0.5;
  double max_start_delay_s = 0.5;  // WALK after a seeded 0..this standing time
  bool write_run_csv = true;     // DIR/<stem>.csv per grid run (max-slope runs write summaries only)
  int csv_every = 1;             // keep every Nth period in those files; 0: write none
  bool by_velocity = false;      // every run walks at `twist` (base_link) instead of the paper's step
  BodyTwist twist;
  bool footprints = false;       // DIR/<stem>_feet.csv per grid run (write_footprints_csv)
  bool randomised = false;       // each seed draws a world from world_ranges (sim/world_draw.hpp)
  sim::WorldRanges world_ranges;
};

struct RunRecord {
  InprocSpec spec;
  RunSummary summary;
  bool climbed = false;
  std::string error;  // non-empty: the run failed
  double wall_s = 0.0;
};

// The fixed task: walked RunSummary::task_m along the heading within the time limit, without an
// overturn or a hold of the gait.
bool task_done(const RunSummary& s);
// advance: metres the gait's walk moves the body per cycle (advance_of).
bool climbed(const RunSummary& s, std::uint32_t min_cycles, double min_progress, double advance);

using RunProgress = std::function<void(std::size_t done, std::size_t total, const RunRecord&)>;

// Runs every (slope, direction, controller, seed); records in input order.
std::vector<RunRecord> run_grid(const RobotModel& model, const GainSchedule* fuzzy, const std::vector<double>& slopes,
                                const std::vector<double>& directions, const std::vector<ControllerSpec>& controllers,
                                const StudyConfig& config, const std::atomic<bool>& cancel, const RunProgress& progress);

struct MaxSlope {
  std::string controller, posture_law;
  double direction_deg = 0.0;
  std::vector<double> per_seed;  // deg, one per seed
  double mean = 0.0, ci_low = 0.0, ci_high = 0.0;
  bool censored = false;         // some seed climbed even the upper end
};

std::vector<MaxSlope> run_max_slope(const RobotModel& model, const GainSchedule* fuzzy,
                                    const std::vector<double>& directions, const std::vector<ControllerSpec>& controllers,
                                    const StudyConfig& config, const std::atomic<bool>& cancel, const RunProgress& progress,
                                    std::vector<RunRecord>& runs);

// CSV writers (columns in the header line of each).
void write_runs_csv(const std::string& path, const std::vector<RunRecord>& runs);
void write_summary_ci_csv(const std::string& path, const std::vector<RunRecord>& runs);
void write_max_slope_csv(const std::string& path, const std::vector<MaxSlope>& results);

}  // namespace hexapod::experiment
