// The study's pieces: statistics over seeds, controller specs, the in-process run against the
// DDS run of the same combination, and the study modes' outputs end to end.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "hexapod/fuzzy/gain_scheduler.hpp"
#include "hexapod/experiment/inproc.hpp"
#include "process.hpp"
#include "hexapod/experiment/stats.hpp"
#include "hexapod/experiment/study.hpp"
#include "robot.hpp"

namespace hexapod::experiment {
namespace {

namespace fs = std::filesystem;

using hexapod::test::robot;

TEST(Stats, MeanAndStudentIntervalOverSeeds) {
  const Estimate e = estimate({1.0, 2.0, 3.0, 4.0, 5.0, NAN});
  EXPECT_EQ(e.n, 5u);  // the NaN is left out
  EXPECT_DOUBLE_EQ(e.mean, 3.0);
  // s = sqrt(2.5), se = s / sqrt(5), t(0.975, 4) = 2.776.
  EXPECT_NEAR(e.ci_high - e.mean, 2.776 * std::sqrt(2.5 / 5.0), 1e-9);
  EXPECT_NEAR(e.mean - e.ci_low, e.ci_high - e.mean, 1e-12);
  const Estimate one = estimate({7.0});
  EXPECT_EQ(one.ci_low, 7.0);
  EXPECT_EQ(one.ci_high, 7.0);
  EXPECT_TRUE(std::isnan(estimate({}).mean));
  EXPECT_DOUBLE_EQ(t_quantile_95(1), 12.706);
  EXPECT_DOUBLE_EQ(t_quantile_95(1000), 1.96);
}

TEST(Study, ControllerSpecsParseNamesAndCustomGains) {
  ControllerSpec k;
  EXPECT_EQ(parse_controller_spec("fuzzy", {}, k), "");
  EXPECT_EQ(k.mode, ControllerMode::kFuzzy);
  EXPECT_EQ(parse_controller_spec("linear:0.4/0.6/0.1/0.1", {}, k), "");
  EXPECT_EQ(k.mode, ControllerMode::kLinearCustom);
  EXPECT_DOUBLE_EQ(k.posture.custom.K_p_y, 0.6);
  EXPECT_DOUBLE_EQ(k.posture.custom.K_d_x, 0.1);
  for (const char* bad : {"pid", "linear:1/2/3", "linear:1/2/3/x", "linear:1/2/3/4/5", "linear:-1/0/0/0", "linear:nan/0/0/0", "linear"})
    EXPECT_NE(parse_controller_spec(bad, {}, k), "") << bad;
}

TEST(Study, ClimbedMeansNoOverturnNoHoldEnoughCyclesAndProgress) {
  RunSummary s;
  s.cycles = 3;
  s.distance_m = 0.12;  // 3 tripod cycles of 5 cm steps advance 0.225 m: 53 %
  GaitParams tripod{0.05, 0.03, 1.6};
  const double a = advance_of(tripod);
  EXPECT_DOUBLE_EQ(a, 0.075);  // 1.5 step lengths a cycle
  EXPECT_TRUE(climbed(s, 3, 0.5, a));
  EXPECT_FALSE(climbed(s, 4, 0.5, a));
  EXPECT_FALSE(climbed(s, 3, 0.6, a)) << "sliding back while the legs cycle is not climbing";
  s.held = true;
  EXPECT_FALSE(climbed(s, 3, 0.5, a));
  s.held = false;
  s.overturned = true;
  EXPECT_FALSE(climbed(s, 3, 0.5, a));
  s.overturned = false;
  s.distance_m = NAN;
  EXPECT_FALSE(climbed(s, 3, 0.5, a));
  // Each gait's own advance: the wave moves 1.2 step lengths a cycle, a velocity walk its speed.
  GaitParams wave = tripod;
  wave.gait = GaitKind::kWave;
  EXPECT_NEAR(advance_of(wave), 0.06, 1e-12);
  GaitParams v = walk_of(robot(), GaitKind::kRipple, true, {0.03, 0.04, 0.0});
  EXPECT_NEAR(advance_of(v), 0.05 * robot().gait.period, 1e-12);
}

// Ripple by velocity, in-process: walks, labels nothing itself, and records footprints whose
// contacts follow the gait (never fewer than four feet down while walking).
TEST(Inproc, RippleByVelocityRecordsFootprints) {
  InprocSpec spec;
  spec.duration_s = 6.0;
  spec.controller = ControllerMode::kNone;
  spec.controller_label = "none ripple";
  spec.gait = GaitKind::kRipple;
  spec.by_velocity = true;
  spec.twist = {0.0, 0.03, 0.0};
  spec.footprints = true;
  std::atomic<bool> cancel{false};
  const InprocResult r = run_inproc(robot(), nullptr, spec, cancel);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.feet.size(), r.rows.size());
  EXPECT_GE(r.summary.cycles, 2u);
  const FootSample& first = r.feet.front();
  const FootSample& last = r.feet.back();
  int fewest = kLegs;
  double walking_s = 0.0;  // the body moves only in PHASE_WALKING (not stepping in)
  for (const Row& row : r.rows)
    if (row.phase == 7) {
      walking_s += spec.period_s;
      int down = 0;
      for (bool c : row.contact) down += c ? 1 : 0;
      fewest = std::min(fewest, down);
    }
  // base_link y (left): the chest moved left of its heading at about 0.03 m/s while walking.
  const double yaw = first.body_yaw, dx = last.body_x - first.body_x, dy = last.body_y - first.body_y;
  const double left = -(dx * std::cos(yaw) + dy * std::sin(yaw));
  EXPECT_NEAR(left / walking_s, 0.03, 0.003) << left << " m in " << walking_s << " s";
  EXPECT_GE(fewest, 4);
  std::ostringstream csv;
  write_footprints_csv(csv, robot(), r.feet);
  EXPECT_EQ(csv.str().substr(0, 53), "time_s,body_x,body_y,body_yaw_deg,FL1_x,FL1_y,FL1_z,F");
}

TEST(Inproc, WalksOnTheFlatWithTheTrueMarginPositive) {
  InprocSpec spec;
  spec.duration_s = 6.0;
  spec.controller = ControllerMode::kNone;
  spec.controller_label = "none";
  std::atomic<bool> cancel{false};
  const InprocResult r = run_inproc(robot(), nullptr, spec, cancel);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.summary.overturned);
  EXPECT_FALSE(r.summary.held);
  EXPECT_GE(r.summary.cycles, 2u);
  EXPECT_GT(r.summary.true_min_margin_m, 0.0);
  EXPECT_EQ(r.summary.true_unstable_fraction, 0.0);
  EXPECT_GT(r.summary.distance_m, 0.1);
  ASSERT_GT(r.rows.size(), 250u);  // 6 s at 50 Hz
  for (const Row& row : r.rows) {  // once walking, some foot is always down
    if (row.cycle >= 1) {
      ASSERT_TRUE(row.has_truth && std::isfinite(row.true_margin_m)) << "t = " << row.time_s;
    }
  }
}

// The paper's start-up defect cannot happen in-process (the IMU is read with the first state),
// but the run must be seed-dependent: a different seed is a different noise and start time.
TEST(Inproc, SeedsChangeTheRunAndTheSameSeedRepeatsIt) {
  InprocSpec spec;
  spec.slope_deg = 18.0;
  spec.duration_s = 4.0;
  spec.controller = ControllerMode::kLinearSmall;
  spec.controller_label = "linear-small";
  std::atomic<bool> cancel{false};
  const InprocResult a = run_inproc(robot(), nullptr, spec, cancel);
  const InprocResult b = run_inproc(robot(), nullptr, spec, cancel);
  spec.seed = 2;
  const InprocResult c = run_inproc(robot(), nullptr, spec, cancel);
  ASSERT_TRUE(a.ok && b.ok && c.ok) << a.error << b.error << c.error;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k].margin_m, b.rows[k].margin_m) << "row " << k;
  EXPECT_NE(a.summary.min_margin_m, c.summary.min_margin_m);
}

// The guard-only baseline: no compensation, but the step 2 guard waits for the COG as a
// controlled run does; plain "none" never waits. On 26 deg the tilted body's COG is off the
// polygon's centroid, so the guard waits for it.
TEST(Inproc, GuardOnlyWaitsAtStepTwoWhereNoControlWalksOn) {
  ControllerSpec guard, none;
  ASSERT_EQ(parse_controller_spec("guard", PostureOptions{}, guard), "");
  ASSERT_EQ(parse_controller_spec("none", PostureOptions{}, none), "");
  EXPECT_TRUE(guard.guard_only);
  EXPECT_EQ(guard.mode, ControllerMode::kNone);
  EXPECT_FALSE(none.guard_only);
  InprocSpec spec;
  spec.slope_deg = 26.0;
  spec.duration_s = 6.0;
  spec.controller = ControllerMode::kNone;
  std::atomic<bool> cancel{false};
  spec.controller_label = "none";
  const InprocResult n = run_inproc(robot(), nullptr, spec, cancel);
  spec.controller_label = "guard";
  spec.guard_only = true;
  const InprocResult g = run_inproc(robot(), nullptr, spec, cancel);
  ASSERT_TRUE(n.ok && g.ok) << n.error << g.error;
  EXPECT_EQ(n.summary.step2_wait_s, 0.0);
  EXPECT_GT(g.summary.step2_wait_s, 0.1);
  EXPECT_LT(g.summary.cycles, n.summary.cycles + 1);
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

int run_experiment(const std::vector<std::string>& args, std::string& out, std::chrono::seconds limit) {
  std::vector<std::string> argv{HEXAPOD_EXPERIMENT_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string base = (fs::temp_directory_path() / ("hexapod_study_cli_" + std::to_string(::getpid()))).string();
  dds::test::Child p(argv, base + ".err", base + ".out");
  const auto rc = p.wait(limit);
  if (!rc) p.signal(SIGKILL);
  out = p.stderr_text() + p.stdout_text();
  return rc ? *rc : -1;
}

TEST(StudyCli, MaxSlopeWritesTheIssueColumnsAndAReport) {
  const fs::path dir = fs::temp_directory_path() / ("hexapod_study_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string out;
  const int rc = run_experiment({"--max-slope", "--seeds", "2", "--controllers", "none", "--slope-directions", "0,90",
                                 "--max-slope-hi", "40", "--resolution", "10", "--duration", "4", "--min-cycles", "1",
                                 "--out", dir.string()},
                                out, std::chrono::seconds(120));
  ASSERT_EQ(rc, 0) << out;
  const auto ms = read_csv(dir / "max_slope.csv");
  ASSERT_EQ(ms.size(), 3u) << out;  // header, direction 0, direction 90
  EXPECT_EQ(ms[0], (std::vector<std::string>{"controller", "posture_law", "direction_deg", "max_slope_deg", "ci_low_deg",
                                            "ci_high_deg", "seeds"}));
  for (std::size_t k = 1; k < ms.size(); ++k) {
    ASSERT_EQ(ms[k].size(), 7u);
    EXPECT_EQ(ms[k][0], "none");
    EXPECT_EQ(ms[k][6], "2");
    const double m = std::stod(ms[k][3]), lo = std::stod(ms[k][4]), hi = std::stod(ms[k][5]);
    EXPECT_LE(lo, m);
    EXPECT_GE(hi, m);
    EXPECT_GE(m, 0.0);
    EXPECT_LT(m, 40.0);  // no robot climbs 40 deg
  }
  // Every run in runs.csv: 2 directions x 2 seeds x (the upper end + 2 halvings).
  EXPECT_EQ(read_csv(dir / "runs.csv").size(), 1u + 2 * 2 * 3) << out;
  EXPECT_NE(out.find("[12/12"), std::string::npos) << "a progress line per run: " << out;
  std::ifstream report(dir / "report.md");
  std::stringstream text;
  text << report.rdbuf();
  EXPECT_NE(text.str().find("| none | 90 |"), std::string::npos) << text.str();
  fs::remove_all(dir);
}

// Randomised worlds through the command line: each seed one world, the same for every controller
// (paired), recorded per run in runs.csv; seeds from --first-seed.
TEST(StudyCli, RandomisedWorldsArePairedAcrossControllersAndRecorded) {
  const fs::path dir = fs::temp_directory_path() / ("hexapod_world_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string out;
  const int rc = run_experiment({"--world", "randomised", "--first-seed", "101", "--seeds", "2", "--controllers",
                                 "none,fuzzy", "--slopes", "10", "--duration", "3", "--csv-every", "0", "--no-plots",
                                 "--no-render", "--out", dir.string()},
                                out, std::chrono::seconds(120));
  ASSERT_EQ(rc, 0) << out;
  const auto rows = read_csv(dir / "runs.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 2) << out;
  const auto& h = rows[0];
  const auto col = [&](const char* name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return static_cast<std::size_t>(it - h.begin());
  };
  const std::size_t seed = col("seed"), wseed = col("world_seed"), mu = col("world_friction"), rough = col("world_roughness_mm");
  std::map<std::string, std::string> world_of_seed;  // seed -> every world column
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k][wseed], rows[k][seed]);
    EXPECT_TRUE(rows[k][seed] == "101" || rows[k][seed] == "102") << rows[k][seed];
    std::string world;
    for (std::size_t c = wseed; c < rows[k].size(); ++c) world += rows[k][c] + ",";
    const auto [it, first] = world_of_seed.try_emplace(rows[k][seed], world);
    if (!first) {
      EXPECT_EQ(it->second, world) << "controllers of one seed walked in different worlds";
    }
    const double friction = std::stod(rows[k][mu]);
    EXPECT_GE(friction, 0.5);
    EXPECT_LE(friction, 1.0);
    EXPECT_LE(std::stod(rows[k][rough]), 5.0);
  }
  ASSERT_EQ(world_of_seed.size(), 2u);
  EXPECT_NE(world_of_seed["101"], world_of_seed["102"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hexapod::experiment
