// hexapod_experiment as a real process: bad command lines, and a tiny grid (slopes 0 and 26,
// no control and fuzzy) run end to end through the gateway, control and plot script, whose
// outputs are checked file by file.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hexapod/mcap/reader.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using hexapod::dds::test::Child;
using hexapod::dds::test::temp_path;

struct Outcome {
  int rc = -1;
  std::string out;  // stdout + stderr
};

Outcome run_experiment(std::vector<std::string> args, std::chrono::seconds timeout) {
  args.insert(args.begin(), HEXAPOD_EXPERIMENT_EXE);
  Child c(args, temp_path("exp.err"), temp_path("exp.out"));
  const auto rc = c.wait(timeout);
  if (!rc) c.signal(SIGKILL);
  return {rc.value_or(-1), c.stdout_text() + c.stderr_text()};
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();  // getline drops a trailing empty cell
  return out;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(split(line));
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

// A PNG: signature, IHDR first (width and height > 0), IEND last.
::testing::AssertionResult is_png(const fs::path& p) {
  const std::string s = slurp(p);
  if (s.size() < 57) return ::testing::AssertionFailure() << p << ": " << s.size() << " bytes";
  if (s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return ::testing::AssertionFailure() << p << ": no PNG signature";
  if (s.compare(12, 4, "IHDR") != 0) return ::testing::AssertionFailure() << p << ": first chunk is not IHDR";
  if (be32(s, 16) == 0 || be32(s, 20) == 0) return ::testing::AssertionFailure() << p << ": zero size";
  if (s.compare(s.size() - 8, 4, "IEND") != 0) return ::testing::AssertionFailure() << p << ": does not end with IEND";
  return ::testing::AssertionSuccess() << be32(s, 16) << "x" << be32(s, 20);
}

TEST(ExperimentCli, HelpExitsZero) {
  const Outcome o = run_experiment({"--help"}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 0);
  EXPECT_NE(o.out.find("--slopes"), std::string::npos);
  EXPECT_NE(o.out.find("--controllers"), std::string::npos);
}

TEST(ExperimentCli, UnknownControllerIsAUsageError) {
  const Outcome o = run_experiment({"--controllers", "none,pid", "--out", temp_path("bad")}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 64);
  EXPECT_NE(o.out.find("pid"), std::string::npos) << o.out;
}

TEST(ExperimentCli, SlopeOutOfRangeIsAUsageError) {
  const Outcome o = run_experiment({"--slopes", "0,90", "--out", temp_path("bad")}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 64);
  EXPECT_NE(o.out.find("90"), std::string::npos) << o.out;
}

TEST(ExperimentCli, MissingOutIsAUsageError) {
  const Outcome o = run_experiment({"--slopes", "0"}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 64);
  EXPECT_NE(o.out.find("--out"), std::string::npos) << o.out;
}

TEST(ExperimentCli, MissingServicesAreAConfigError) {
  const Outcome o = run_experiment({"--out", temp_path("bad"), "--bin-dir", "/nonexistent"}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.out.find("/nonexistent/hexapod_gateway"), std::string::npos) << o.out;
}

TEST(ExperimentRun, TinyGridWritesEveryOutput) {
  const fs::path dir = temp_path("grid");
  fs::remove_all(dir);
  const std::vector<std::string> slopes{"0", "26"}, controllers{"none", "fuzzy"};
  const Outcome o = run_experiment({"--slopes", "0,26", "--controllers", "none,fuzzy", "--duration", "4", "--out", dir.string(),
                                    "--domain", std::to_string(hexapod::dds::test::random_domain())},
                                   std::chrono::seconds(120));
  ASSERT_EQ(o.rc, 0) << o.out;

  const auto summary = read_csv(dir / "summary.csv");
  ASSERT_EQ(summary.size(), 1u + slopes.size() * controllers.size()) << slurp(dir / "summary.csv");
  const std::vector<std::string> columns{"slope_deg", "direction_deg", "controller", "posture_law", "seed", "overturned",
                                         "held", "min_margin_m", "mean_margin_m", "true_min_margin_m",
                                         "true_unstable_fraction", "max_tilt_deg", "max_imu_x_deg", "distance_m",
                                         "distance_per_min_m", "step2_wait_s", "walk_time_s", "cycles",
                                         "true_min_margin_all_m", "outside_s", "outside_s_per_m", "task_m", "task_time_s"};
  EXPECT_EQ(summary[0], columns);
  const std::string report = slurp(dir / "report.md");
  std::size_t row = 1;
  for (const auto& slope : slopes) {
    for (const auto& ctrl : controllers) {
      SCOPED_TRACE(slope + " " + ctrl);
      ASSERT_EQ(summary[row].size(), columns.size());
      EXPECT_EQ(summary[row][0], slope);
      EXPECT_EQ(summary[row][2], ctrl);
      EXPECT_TRUE(summary[row][5] == "0" || summary[row][5] == "1");
      EXPECT_GE(std::stoi(summary[row][17]), 0);  // cycles: an integer (a held gait completes none)
      ++row;
      const std::string stem = "slope" + slope + "_" + ctrl;
      const auto rows = read_csv(dir / (stem + ".csv"));
      ASSERT_GT(rows.size(), 100u);  // 4 s at 50 Hz is 200 periods; a few may be dropped
      ASSERT_EQ(rows[0][0], "time_s");
      ASSERT_EQ(rows[0][1], "stability_margin_m");
      double previous = -1.0;
      for (std::size_t k = 1; k < rows.size(); ++k) {
        ASSERT_EQ(rows[k].size(), rows[0].size()) << "line " << k;
        const double t = std::stod(rows[k][0]);
        ASSERT_GT(t, previous) << "line " << k;
        previous = t;
        ASSERT_TRUE(std::isfinite(std::stod(rows[k][1]))) << "line " << k;
      }
      EXPECT_GT(previous, 3.0);
      EXPECT_EQ(fs::exists(dir / (stem + ".png")), ctrl == controllers.back());  // one picture per slope
      EXPECT_NE(report.find("| " + slope + " | " + ctrl + " |"), std::string::npos) << "report.md lacks the run";
      EXPECT_NE(report.find(stem + ".csv"), std::string::npos);
    }
  }
  for (const auto& slope : slopes) EXPECT_TRUE(is_png(dir / ("slope" + slope + "_" + controllers.back() + ".png")));
  for (const char* fig : {"fig22_margin_vs_time.png", "fig24_26_imu_x.png"}) EXPECT_TRUE(is_png(dir / fig)) << fig;
  EXPECT_NE(report.find("fig22_margin_vs_time.png"), std::string::npos);
  EXPECT_NE(report.find("Against the paper"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ExperimentCli, McapWithTheInProcessEngineIsAUsageError) {
  const Outcome o = run_experiment({"--engine", "inproc", "--mcap", "--out", temp_path("bad")}, std::chrono::seconds(20));
  EXPECT_EQ(o.rc, 64) << o.out;
  EXPECT_NE(o.out.find("--mcap"), std::string::npos) << o.out;
}

// --mcap: hexapod_record beside each DDS run, from the run's first period (the lockstep gateway
// waits for it), every period of the run in the file.
TEST(ExperimentRun, McapRecordsEveryPeriodOfTheRun) {
  const fs::path dir = temp_path("mcap_run");
  fs::remove_all(dir);
  const Outcome o = run_experiment({"--engine", "dds", "--slopes", "0", "--controllers", "fuzzy", "--duration", "4", "--mcap",
                                    "--no-render", "--no-plots", "--out", dir.string(), "--domain",
                                    std::to_string(hexapod::dds::test::random_domain())},
                                   std::chrono::seconds(120));
  ASSERT_EQ(o.rc, 0) << o.out;
  std::ifstream in(dir / "slope0_fuzzy.mcap.json");
  const auto s = nlohmann::json::parse(in, nullptr, false);
  ASSERT_TRUE(s.is_object()) << o.out;
  EXPECT_EQ(s["lost"], 0);
  std::uint64_t joint_states = 0;
  for (const auto& t : s["topics"])
    if (t["topic"] == "/hexapod/joint_states") joint_states = t["written"];
  EXPECT_GE(joint_states, 200u);  // 4 simulated seconds at 50 Hz
  hexapod::mcap::Reader reader((dir / "slope0_fuzzy.mcap").string());
  std::uint64_t read = 0;
  const auto st = reader.read_all([&](const hexapod::mcap::Message&) { ++read; });
  EXPECT_TRUE(reader.complete());
  EXPECT_FALSE(st.truncated);
  EXPECT_EQ(read, s["messages"].get<std::uint64_t>());
  fs::remove_all(dir);
}

}  // namespace
