// The per-run summary: which rows the margin statistics use, times from SimTruth, the CSV formats.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "hexapod/experiment/record.hpp"

namespace hexapod::experiment {
namespace {

// A row of period k (20 ms) with the given phase, cycle and margin; truth present.
Row make_row(int k, std::uint8_t phase, std::uint32_t cycle, double margin, bool overturned = false) {
  Row r;
  r.stamp_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(k) * 20'000'000;
  r.has_stability = true;
  r.margin_m = margin;
  r.phase = phase;
  r.cycle = cycle;
  r.has_imu = true;
  r.imu_x_deg = 1.0;
  r.has_truth = true;
  r.sim_time = 0.5 + 0.02 * k;
  r.tilt_deg = 2.0 + 0.1 * k;
  r.distance_m = 0.001 * k;
  r.overturned = overturned;
  return r;
}

// The true minimum is taken over settled supports; the swap instant (other feet than before and
// after) and a two-foot sample count as unstable but not in the minimum.
TEST(Summary, TrueMinimumOverSettledSupportsTheFractionOverEverySample) {
  const std::array<bool, kLegs> a{false, true, false, true, false, true}, b{true, false, true, false, true, false},
      swap{false, true, true, false, false, true}, two{false, true, false, true, false, false};
  std::vector<Row> rows;
  const std::array<std::array<bool, kLegs>, 8> feet{a, a, a, swap, b, b, two, b};
  const std::array<double, 8> true_margin{0.03, 0.02, 0.03, -0.075, 0.04, 0.04, -0.03, 0.04};
  for (int k = 0; k < 8; ++k) {
    rows.push_back(make_row(k, 3, 1, 0.03));
    rows.back().contact = feet[k];
    rows.back().true_margin_m = true_margin[k];
  }
  assign_times(rows);
  const RunSummary s = summarize(rows, 26.0, "fuzzy", 1, "");
  EXPECT_DOUBLE_EQ(s.true_min_margin_m, 0.02);  // not -0.075 (swap), not -0.03 (two feet)
  EXPECT_DOUBLE_EQ(s.true_unstable_fraction, 2.0 / 8.0);
}

// The fixed task: the time from the first walking row to the row that reached the distance;
// the time outside the feet counts fewer than 3 feet down and a negative true margin, per metre.
TEST(Summary, TaskTimeAndTimeOutsideTheFeetPerMetre) {
  const std::array<bool, kLegs> a{false, true, false, true, false, true}, two{false, true, false, true, false, false};
  std::vector<Row> rows;
  for (int k = 0; k < 40; ++k) {
    rows.push_back(make_row(k, k < 5 ? 1 : 3, k < 10 ? 0 : 1, 0.03));  // STAND, then walking from row 5
    rows.back().contact = k == 20 ? two : a;
    rows.back().true_margin_m = k == 30 || k == 31 ? -0.01 : 0.02;
    rows.back().distance_m = 0.01 * k;
  }
  assign_times(rows);
  const RunSummary s = summarize(rows, 22.0, "fuzzy", 2, "", 0.25);
  EXPECT_DOUBLE_EQ(s.task_m, 0.25);
  EXPECT_NEAR(s.task_time_s, 0.02 * (25 - 5), 1e-9);  // 0.25 m at row 25, walking since row 5
  EXPECT_NEAR(s.outside_s, 3 * 0.02, 1e-9);           // rows 20, 30, 31
  EXPECT_NEAR(s.outside_s_per_m, 3 * 0.02 / 0.39, 1e-9);
  // Not reached: NaN, not a time.
  EXPECT_TRUE(std::isnan(summarize(rows, 22.0, "fuzzy", 2, "", 0.5).task_time_s));
  EXPECT_TRUE(std::isnan(summarize(rows, 22.0, "fuzzy", 2, "").task_time_s));
}

TEST(Summary, MarginWindowIsWalkingAfterTheFirstCycleUntilTheOverturn) {
  std::vector<Row> rows{
      make_row(0, 1, 0, 0.001),   // standing (step 1): excluded
      make_row(1, 2, 0, 0.002),   // first cycle, start-up transient: excluded
      make_row(2, 3, 1, 0.050),   // walking, cycle 1: in
      make_row(3, 4, 1, 0.030),   // in
      make_row(4, 5, 1, -0.5),    // HOLD (not walking): excluded
      make_row(5, 2, 2, 0.040),   // in
      make_row(6, 3, 2, 0.020, true),  // overturn latches here: excluded from then on
      make_row(7, 3, 2, -0.3, true),
  };
  assign_times(rows);
  const RunSummary s = summarize(rows, 26.0, "none", 2, "tilt");
  EXPECT_EQ(s.margin_samples, 3u);
  EXPECT_DOUBLE_EQ(s.min_margin_m, 0.030);
  EXPECT_NEAR(s.mean_margin_m, (0.050 + 0.030 + 0.040) / 3.0, 1e-12);
  EXPECT_TRUE(s.overturned);
  EXPECT_NEAR(s.overturn_time_s, 0.5 + 0.02 * 6, 1e-9);
  EXPECT_NEAR(s.max_tilt_deg, 2.7, 1e-12);  // the whole run, the fall included
  EXPECT_NEAR(s.distance_m, 0.007, 1e-12);  // the last sample
  EXPECT_EQ(s.cycles, 2u);
  EXPECT_EQ(s.overturn_cause, "tilt");
}

TEST(Summary, EmptyWindowGivesNanNotZero) {
  std::vector<Row> rows{make_row(0, 1, 0, 0.05), make_row(1, 2, 0, 0.04)};
  const RunSummary s = summarize(rows, 0.0, "fuzzy", 0, "");
  EXPECT_EQ(s.margin_samples, 0u);
  EXPECT_TRUE(std::isnan(s.min_margin_m));
  EXPECT_TRUE(std::isnan(s.mean_margin_m));
  EXPECT_FALSE(s.overturned);
}

TEST(Summary, RowsWithoutTruthGetTheirTimeFromTheStampOffset) {
  std::vector<Row> rows{make_row(0, 2, 0, 0.05), make_row(1, 2, 0, 0.05), make_row(2, 2, 0, 0.05)};
  rows[0].has_truth = false;  // a lost best-effort sample
  rows[2].has_truth = false;
  assign_times(rows);
  EXPECT_NEAR(rows[0].time_s, 0.50, 1e-6);
  EXPECT_NEAR(rows[1].time_s, 0.52, 1e-6);
  EXPECT_NEAR(rows[2].time_s, 0.54, 1e-6);
  const RunSummary s = summarize(rows, 0.0, "none", 0, "");
  EXPECT_EQ(s.rows_missing_truth, 2u);
}

TEST(Summary, SummaryCsvHasExactlyTheIssueColumns) {
  std::ostringstream out;
  write_summary_header(out);
  RunSummary s;
  s.slope_deg = 22;
  s.controller = "linear-large";
  s.overturned = true;
  s.min_margin_m = 0.0123;
  s.mean_margin_m = 0.0456;
  s.max_tilt_deg = 61.25;
  s.distance_m = 0.125;
  s.cycles = 3;
  s.direction_deg = 45;
  s.posture_law = "positional";
  s.seed = 4;
  s.true_min_margin_m = -0.002;
  s.true_unstable_fraction = 0.25;
  s.max_imu_x_deg = 54.5;
  s.distance_per_min_m = 1.5;
  s.step2_wait_s = 2.25;
  s.walk_time_s = 5.0;
  s.true_min_margin_all_m = -0.004;
  s.outside_s = 0.5;
  s.outside_s_per_m = 4.0;
  s.task_m = 0.5;
  write_summary_line(out, s);
  // The issue's columns (slope ... cycles) with the study's (direction, law, seed, ground truth,
  // throughput) among them.
  EXPECT_EQ(out.str(),
            "slope_deg,direction_deg,controller,posture_law,seed,overturned,held,min_margin_m,mean_margin_m,"
            "true_min_margin_m,true_unstable_fraction,max_tilt_deg,max_imu_x_deg,distance_m,distance_per_min_m,"
            "step2_wait_s,walk_time_s,cycles,true_min_margin_all_m,outside_s,outside_s_per_m,task_m,task_time_s\n"
            "22,45,linear-large,positional,4,1,0,0.012300,0.045600,-0.002000,0.2500,61.250,54.500,0.1250,1.5000,2.250,5.000,3,"
            "-0.004000,0.500,4.000,0.5,nan\n");
}

TEST(Summary, RunCsvHasOneLinePerStabilitySampleAndNamesTheLegs) {
  const RobotModel model = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  std::vector<Row> rows{make_row(0, 2, 0, 0.05), make_row(1, 2, 0, 0.05)};
  rows[0].contact = {true, false, true, false, true, false};
  Row imu_only;  // an IMU sample whose stability sample never came: not a line
  imu_only.stamp_ns = rows[1].stamp_ns + 20'000'000;
  imu_only.has_imu = true;
  rows.push_back(imu_only);
  assign_times(rows);
  std::ostringstream out;
  write_run_csv(out, rows, model);
  std::istringstream in(out.str());
  std::string header, first, second, extra;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_NE(header.find("time_s,stability_margin_m,cog_proj_x_m,cog_proj_y_m,ideal_cog_x_m,ideal_cog_y_m"), std::string::npos);
  for (const auto& leg : model.legs) EXPECT_NE(header.find("contact_" + leg.name), std::string::npos) << leg.name;
  EXPECT_NE(first.find(",3,1,0,1,0,1,0,"), std::string::npos) << first;  // three feet down, per-leg flags
}

}  // namespace
}  // namespace hexapod::experiment
