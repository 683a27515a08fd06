// The project's headline result (README, docs/experiments/claims/claims.md), through the real
// processes: hexapod_control and hexapod_gateway --backend sim --lockstep --world randomised over
// DDS, run by hexapod_experiment --engine dds, on the test set's worlds 1-10 (fixed here). On
// 26 deg uphill the default controller (fuzzy PD, integrating law) does the study's task (walk
// 0.5 m along the heading within 30 s, never overturned or held) in most worlds, and without
// control the robot fails it in most. And the in-process engine of the study gives the
// processes' figures in the same world.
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

bool task_done(const Summary& s, const std::string& ctrl) {
  return num(s, ctrl, "overturned") == 0.0 && num(s, ctrl, "held") == 0.0 && std::isfinite(num(s, ctrl, "task_time_s"));
}

const std::vector<std::string> kTask{"--world", "randomised", "--task", "0.5", "--duration", "30"};

// The README's headline on these ten worlds, with room for one world near its tipping point to go
// the other way between the engines: in-process fuzzy did the task in worlds 2, 3, 4, 6, 8, 9
// and 10, no control in world 2 only, 10 of its 20 runs overturned
// (docs/experiments/claims/runs.csv, 26 deg, heading 0); through the processes the same worlds.
TEST(Headline, On26DegUphillOnRandomisedWorldsFuzzyDoesTheTaskWhereNoControlFails) {
  int fuzzy = 0, none = 0;
  std::string seen;
  for (int world = 1; world <= 10; ++world) {
    SCOPED_TRACE("world " + std::to_string(world));
    std::vector<std::string> args{"--engine", "dds", "--slopes", "26", "--controllers", "none,fuzzy", "--jobs", "2",
                                  "--seed", std::to_string(world), "--domain", std::to_string(hexapod::dds::test::random_domain())};
    args.insert(args.end(), kTask.begin(), kTask.end());
    const Summary s = experiment(args, "dds26_" + std::to_string(world), "summary.csv");
    ASSERT_EQ(s.size(), 2u) << last_summary_text();
    fuzzy += task_done(s, "fuzzy") ? 1 : 0;
    none += task_done(s, "none") ? 1 : 0;
    seen += "world " + std::to_string(world) + ":\n" + last_summary_text();
  }
  SCOPED_TRACE(seen);
  EXPECT_GE(fuzzy, 6) << "fuzzy did the task in " << fuzzy << " of 10 worlds";
  EXPECT_LE(none, 2) << "no control did the task in " << none << " of 10 worlds";
}

// The study runs in-process (include/hexapod/experiment/inproc.hpp): the same control core, safety filter and
// simulator in the gateway's lockstep order. It must give what the processes give, in the same randomised world.
TEST(Headline, InProcessRunMatchesTheDdsRunOfTheSameWorld) {
  const std::vector<std::string> common{"--slopes", "26", "--controllers", "none,fuzzy", "--max-start-delay", "0"};
  std::vector<std::string> dds{"--engine", "dds", "--seed", "2", "--domain", std::to_string(hexapod::dds::test::random_domain())};
  std::vector<std::string> inproc{"--engine", "inproc", "--first-seed", "2", "--seeds", "1"};
  for (auto* v : {&dds, &inproc}) {
    v->insert(v->end(), common.begin(), common.end());
    v->insert(v->end(), kTask.begin(), kTask.end());
  }
  const Summary a = experiment(dds, "dds26", "summary.csv");
  SCOPED_TRACE("dds: " + last_summary_text());
  const Summary b = experiment(inproc, "inproc26", "runs.csv");
  SCOPED_TRACE("inproc: " + last_summary_text());
  for (const char* c : {"none", "fuzzy"}) {
    SCOPED_TRACE(c);
    ASSERT_EQ(a.count(c), 1u);
    ASSERT_EQ(b.count(c), 1u);
    EXPECT_EQ(task_done(a, c), task_done(b, c));
    EXPECT_NEAR(num(a, c, "task_time_s"), num(b, c, "task_time_s"), 1.0);
    EXPECT_NEAR(num(a, c, "true_min_margin_m"), num(b, c, "true_min_margin_m"), 0.005);
    EXPECT_NEAR(num(a, c, "step2_wait_s"), num(b, c, "step2_wait_s"), 0.5);
  }
}

}  // namespace
