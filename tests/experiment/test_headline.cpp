// The project's headline result (docs/experiments.md), through the real processes: hexapod_control
// and hexapod_gateway --backend sim --lockstep over DDS, run by hexapod_experiment --engine dds.
// On 26 deg uphill the default controller (fuzzy PD, integrating law) climbs with the true
// margin (the simulator's centre of mass against the feet in contact) above zero in every seed;
// without control the robot is statically unstable for a fifth of the walk and slides back.
// And the in-process engine of the study gives the DDS run's figures.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using Summary = std::map<std::string, std::map<std::string, std::string>>;  // controller -> column -> value

Summary read_summary(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> header;
  Summary out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    out[row["controller"]] = row;
  }
  return out;
}

double num(const Summary& s, const std::string& ctrl, const std::string& col) {
  const auto r = s.find(ctrl);
  if (r == s.end() || r->second.count(col) == 0) return NAN;
  return std::stod(r->second.at(col));
}

std::string& last_summary_text() {
  static std::string text;
  return text;
}

// Runs hexapod_experiment; returns its summary file (summary.csv or runs.csv) read back.
Summary experiment(const std::vector<std::string>& args, const std::string& name, const char* file) {
  const fs::path dir = fs::temp_directory_path() / ("hexapod_headline_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::string> argv{HEXAPOD_EXPERIMENT_EXE, "--out", dir.string(), "--no-render", "--no-plots"};
  argv.insert(argv.end(), args.begin(), args.end());
  hexapod::dds::test::Child p(argv, dir.string() + ".err", dir.string() + ".out");
  const auto rc = p.wait(std::chrono::seconds(240));
  if (!rc) p.signal(SIGKILL);
  EXPECT_EQ(rc.value_or(-1), 0) << p.stderr_text();
  Summary s = read_summary(dir / file);
  // On a failure, the rows the figures came from (the run directory is removed).
  std::ifstream in(dir / file);
  std::stringstream text;
  text << in.rdbuf();
  last_summary_text() = text.str();
  fs::remove_all(dir);
  return s;
}

TEST(Headline, On26DegUphillFuzzyKeepsTheTrueMarginWhereNoControlSlidesBack) {
  for (int seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Summary s = experiment({"--engine", "dds", "--slopes", "26", "--controllers", "none,fuzzy", "--duration", "20",
                                  "--seed", std::to_string(seed), "--domain",
                                  std::to_string(hexapod::dds::test::random_domain())},
                                 "dds26_" + std::to_string(seed), "summary.csv");
    SCOPED_TRACE(last_summary_text());
    ASSERT_EQ(s.size(), 2u);
    // Fuzzy PD: climbs, never held, the true margin positive wherever three feet are down and
    // the COM outside the feet in contact only at the tripod's swaps (under 10 % of the walk).
    EXPECT_EQ(num(s, "fuzzy", "overturned"), 0.0);
    EXPECT_EQ(num(s, "fuzzy", "held"), 0.0);
    EXPECT_GT(num(s, "fuzzy", "true_min_margin_m"), 0.0);
    EXPECT_LT(num(s, "fuzzy", "true_unstable_fraction"), 0.1);
    EXPECT_GT(num(s, "fuzzy", "distance_per_min_m"), 1.5);
    // No control: statically unstable for over a fifth of the walk, and no progress up the slope.
    // Never held either: the figures are those of a walk (a hold used to come from the host's
    // scheduling, judged on the wall clock: control --lockstep, tests/system/test_lockstep.cpp).
    EXPECT_EQ(num(s, "none", "held"), 0.0);
    EXPECT_GT(num(s, "none", "true_unstable_fraction"), 0.2);
    EXPECT_LT(num(s, "none", "distance_per_min_m"), 0.3);
  }
}

// The study runs in-process (include/hexapod/experiment/inproc.hpp): the same control core, safety filter and
// simulator in the gateway's lockstep order. It must give what the processes give.
TEST(Headline, InProcessRunMatchesTheDdsRunOfTheSameCombination) {
  const std::vector<std::string> common{"--slopes", "18", "--controllers", "fuzzy", "--duration", "12"};
  std::vector<std::string> dds{"--engine", "dds", "--seed", "1", "--domain", std::to_string(hexapod::dds::test::random_domain())};
  std::vector<std::string> inproc{"--engine", "inproc", "--seeds", "1", "--max-start-delay", "0"};
  dds.insert(dds.end(), common.begin(), common.end());
  inproc.insert(inproc.end(), common.begin(), common.end());
  const Summary a = experiment(dds, "dds18", "summary.csv");
  SCOPED_TRACE("dds: " + last_summary_text());
  const Summary b = experiment(inproc, "inproc18", "runs.csv");
  SCOPED_TRACE("inproc: " + last_summary_text());
  ASSERT_EQ(a.count("fuzzy"), 1u);
  ASSERT_EQ(b.count("fuzzy"), 1u);
  EXPECT_EQ(num(a, "fuzzy", "held"), 0.0);
  EXPECT_NEAR(num(a, "fuzzy", "cycles"), num(b, "fuzzy", "cycles"), 1.0);
  EXPECT_NEAR(num(a, "fuzzy", "min_margin_m"), num(b, "fuzzy", "min_margin_m"), 0.003);
  EXPECT_NEAR(num(a, "fuzzy", "true_min_margin_m"), num(b, "fuzzy", "true_min_margin_m"), 0.005);
  EXPECT_NEAR(num(a, "fuzzy", "distance_m"), num(b, "fuzzy", "distance_m"), 0.1 * num(a, "fuzzy", "distance_m"));
  EXPECT_NEAR(num(a, "fuzzy", "step2_wait_s"), num(b, "fuzzy", "step2_wait_s"), 0.5);
}

}  // namespace
