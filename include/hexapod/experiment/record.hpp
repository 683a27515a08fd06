// One row per control period of a run, joined from the topics the runner records, and the
// per-run summary computed from the rows. Pure: no DDS here, so the summary is unit-testable.
//
// Rows are keyed by the stamp of the JointState sample they describe: StabilityState, Imu and
// SimTruth of one period all carry that stamp (the gateway stamps with simulated time).
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "hexapod/core/model.hpp"

namespace hexapod::experiment {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Row {
  std::int64_t stamp_ns = 0;
  double time_s = kNaN;  // simulated time of the period, s (from SimTruth.sim_time)
  // hexapod_msgs/StabilityState: S_m, projected and ideal COG in {G}, e, theta_c.
  bool has_stability = false;
  double margin_m = kNaN;
  double cog_proj_x = kNaN, cog_proj_y = kNaN, ideal_x = kNaN, ideal_y = kNaN;
  double e_x = kNaN, e_y = kNaN;
  double theta_c_x_deg = kNaN, theta_c_y_deg = kNaN;
  std::uint8_t phase = 0, supporting_set = 0, controller = 0;
  std::uint32_t cycle = 0;  // GaitState.cycle_count when the row arrived
  // sensor_msgs/Imu: rotation about X_0 (gamma, the paper's "IMU X angle") and Y_0 (beta), deg.
  bool has_imu = false;
  double imu_x_deg = kNaN, imu_y_deg = kNaN;
  // hexapod_msgs/SimTruth: ground truth.
  bool has_truth = false;
  double sim_time = kNaN, tilt_deg = kNaN, distance_m = kNaN, uphill_m = kNaN;
  std::array<bool, kLegs> contact{};
  double true_margin_m = kNaN;  // SimTruth.true_margin_m: COM along gravity vs the feet in contact
  bool overturned = false;
};

struct RunSummary {
  double slope_deg = 0.0;
  double direction_deg = 0.0;   // uphill direction from the heading
  std::string controller;
  std::string posture_law;
  std::uint64_t seed = 0;
  bool overturned = false;
  bool held = false;            // the gait entered its fault hold after walking began (e.g. guard timeout)
  double overturn_time_s = kNaN;  // simulated time the overturn latched
  std::string overturn_cause;
  double min_margin_m = kNaN, mean_margin_m = kNaN;  // over the window below; NaN if it is empty
  std::size_t margin_samples = 0;                    // rows in that window
  // Ground truth over the same window: the minimum true margin over settled supports (at least 3
  // feet down, the same feet as the rows before and after: not the tripod's swap instants), and
  // the fraction of rows with the COM outside the feet in contact (every row counted).
  double true_min_margin_m = kNaN, true_unstable_fraction = kNaN;
  double true_min_margin_all_m = kNaN;  // the same over every walking sample, the swaps' slivers included
  double max_tilt_deg = kNaN;     // angle off the slope normal (the overturn criterion), whole run
  double max_imu_x_deg = kNaN;    // |IMU X angle| (absolute, as the paper's Figs. 24 and 26), whole run
  double distance_m = kNaN;
  double walk_time_s = 0.0;       // from the first walking row to the end (or the overturn)
  double distance_per_min_m = kNaN;
  double step2_wait_s = 0.0;      // time spent in step 2 waiting for the guard of Fig. 20
  std::uint32_t cycles = 0;
  // Time walking with the COM outside the feet in contact (true margin < 0, or fewer than 3 feet
  // down: no polygon holds it), and that per metre walked along the heading (NaN under 1 cm).
  double outside_s = 0.0, outside_s_per_m = kNaN;
  // The fixed task (task_m > 0): walk task_m along the heading; task_time_s from the first walking
  // row to the row that reached it, NaN when it was not reached.
  double task_m = 0.0, task_time_s = kNaN;
  // Completeness of the recording (best-effort topics may drop a sample under load).
  std::size_t rows = 0, rows_missing_imu = 0, rows_missing_truth = 0;
};

// True for the walking phases STEP_2..STEP_4 of GaitState.
bool is_walking_phase(std::uint8_t phase);

// Fills time_s from sim_time: the offset between stamp and sim_time is the same for every row,
// so rows that lack a SimTruth sample still get their time.
void assign_times(std::vector<Row>& rows);

// The margin window is the walking cycles after the start-up transient: rows in a walking phase
// once the first gait cycle is complete (cycle >= 1), up to the period the overturn latched.
// task_m > 0: also the time to walk that far (RunSummary::task_time_s).
RunSummary summarize(const std::vector<Row>& rows, double slope_deg, const std::string& controller,
                     std::uint32_t final_cycles, const std::string& overturn_cause, double task_m = 0.0);

// The per-run CSV (header line, one line per row with a StabilityState, ordered by time).
void write_run_csv(std::ostream& out, const std::vector<Row>& rows, const RobotModel& model);

// summary.csv: one line per run, columns kSummaryColumns.
extern const char* const kSummaryColumns;
void write_summary_header(std::ostream& out);
void write_summary_line(std::ostream& out, const RunSummary& s);

}  // namespace hexapod::experiment
