// Bad FLL of every kind gives a FuzzyError naming the source and the problem; NaN inputs give
// the documented result.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "fuzzy_test_util.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod {
namespace {

using test::cut;
using test::replace_once;

std::string error_of(const std::string& fll, const std::string& source = "bad.fll") {
  try {
    FuzzyGainScheduler::from_string(fll, source);
  } catch (const FuzzyError& e) {
    return e.what();
  }
  return "<no error>";
}

const std::string& shipped() {
  static const std::string text = test::read_text(test::kFllPath);
  return text;
}

TEST(FuzzyErrors, ShippedFileLoadsFromPath) {
  const FuzzyGainScheduler s = FuzzyGainScheduler::from_file(test::kFllPath);
  EXPECT_EQ(s.source(), test::kFllPath);
  EXPECT_TRUE(s.evaluate(Axis::y, 1.0, 2.0).valid);
}

TEST(FuzzyErrors, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/fuzzy_pd.fll";
  try {
    FuzzyGainScheduler::from_file(path);
    FAIL() << "no FuzzyError";
  } catch (const FuzzyError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("cannot open"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  }
}

TEST(FuzzyErrors, DirectoryIsNotAFile) {
  const std::string what = [] {
    try {
      FuzzyGainScheduler::from_file("/tmp");
    } catch (const FuzzyError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  }();
  EXPECT_EQ(what, "/tmp: not a regular file");
}

TEST(FuzzyErrors, BadFileOnDiskNamesTheFileAndTheTerm) {
  const std::string path = ::testing::TempDir() + "fuzzy_bad_rule.fll";
  {
    std::ofstream out(path);
    out << replace_once(shipped(), "e_y is PB and de_y is PB then", "e_y is PB and de_y is HUGE then");
  }
  try {
    FuzzyGainScheduler::from_file(path);
    FAIL() << "no FuzzyError";
  } catch (const FuzzyError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("HUGE"), std::string::npos) << what;
    EXPECT_NE(what.find("rule 25 of rule block 'y_axis'"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

struct BadCase {
  const char* name;
  std::string fll;
  std::vector<std::string> expected;  // substrings of the message
};

std::vector<BadCase> bad_cases() {
  const std::string& s = shipped();
  return {
      {"Empty", "", {"missing input variable 'e_x'"}},
      {"NoColon", "Engine: x\nInputVariable: e_x\n  range -1 1\n", {"malformed FLL", "expected a colon"}},
      {"UnknownTermClass", replace_once(s, "ZO Triangle -20.000", "ZO Foo -20.000"),
       {"malformed FLL", "Foo"}},
      {"UnknownTermInRule", replace_once(s, "de_x is ZO then K_p_x is PB", "de_x is ZERO then K_p_x is PB"),
       {"rule 13 of rule block 'x_axis'", "ZERO"}},
      {"UnknownOutputTerm", replace_once(s, "then K_p_y is PSS", "then K_p_y is TINY"), {"TINY"}},
      {"MissingVariable", cut(s, "InputVariable: de_y", "OutputVariable: K_p_x"),
       {"missing input variable 'de_y'"}},
      {"MissingOutput", cut(s, "OutputVariable: K_d_y", "RuleBlock: x_axis"),
       {"missing output variable 'K_d_y'"}},
      {"UnexpectedVariable", replace_once(s, "InputVariable: e_x", "InputVariable: z\n  range: 0 1\n  term: A Ramp 0 1\nInputVariable: e_x"),
       {"unexpected input variable 'z'"}},
      {"DuplicateVariable", replace_once(s, "InputVariable: e_x", "InputVariable: e_y\n  range: 0 1\n  term: A Ramp 0 1\nInputVariable: e_x"),
       {"'e_y' is defined more than once"}},
      {"UnsupportedTermType", replace_once(s, "ZO Triangle -20.000 0.000 20.000", "ZO Gaussian 0.000 8.000"),
       {"term 'ZO' of variable 'e_x'", "Gaussian is not supported"}},
      {"UnorderedTriangle", replace_once(s, "ZO Triangle -20.000 0.000 20.000", "ZO Triangle 20.000 0.000 -20.000"),
       {"'ZO' of variable 'e_x'", "a <= b <= c"}},
      {"DuplicateTerm", replace_once(s, "term: ZO Triangle -20.000 0.000 20.000", "term: ZO Triangle -20.000 0.000 20.000\n  term: ZO Triangle -5 0 5"),
       {"two terms named 'ZO'"}},
      {"InfiniteRange", replace_once(s, "range: -40.000 40.000", "range: -inf 40.000"), {"'e_x'", "finite range"}},
      {"NotCentroid", replace_once(s, "defuzzifier: Centroid 100", "defuzzifier: Bisector 100"),
       {"'K_p_x'", "defuzzifier must be Centroid"}},
      {"NoDefuzzifier", replace_once(s, "defuzzifier: Centroid 100", "defuzzifier: none"), {"not ready", "K_p_x"}},
      {"NotMaximum", replace_once(s, "aggregation: Maximum", "aggregation: AlgebraicSum"), {"aggregation must be Maximum"}},
      {"LockPrevious", replace_once(s, "lock-previous: false", "lock-previous: true"), {"lock-previous"}},
      {"ProductImplication", replace_once(s, "implication: Minimum", "implication: AlgebraicProduct"),
       {"rule block 'x_axis'", "implication must be Minimum"}},
      {"ProductConjunction", replace_once(s, "conjunction: Minimum", "conjunction: AlgebraicProduct"),
       {"conjunction must be Minimum"}},
      {"OtherActivation", replace_once(s, "activation: General", "activation: Highest 2"), {"activation must be General"}},
      {"OrWithoutDisjunction", replace_once(s, "if e_x is NB and de_x is NB", "if e_x is NB or de_x is NB"),
       {"not ready", "disjunction"}},
      {"OrOperator",
       replace_once(replace_once(s, "if e_x is NB and de_x is NB", "if e_x is NB or de_x is NB"),
                    "disjunction: none", "disjunction: Maximum"),
       {"rule 1 of rule block 'x_axis'", "'or' is not supported"}},
      {"Hedge", replace_once(s, "if e_x is NB and de_x is NB", "if e_x is very NB and de_x is NB"), {"hedges"}},
      {"MixedAxes", replace_once(s, "if e_x is NB and de_x is NB", "if e_x is NB and de_y is NB"),
       {"rule 1 of rule block 'x_axis'", "one axis"}},
      {"NegativeWeight", replace_once(s, "then K_p_x is PSS and K_d_x is PSS\n", "then K_p_x is PSS and K_d_x is PSS with -1\n"),
       {"weight"}},
      {"NoRulesForAxis", replace_once(s, "and de_y\n  enabled: true", "and de_y\n  enabled: false"),
       {"no enabled rule drives axis y"}},
  };
}

TEST(FuzzyErrors, EveryBadFileNamesSourceAndProblem) {
  for (const BadCase& c : bad_cases()) {
    const std::string what = error_of(c.fll);
    EXPECT_EQ(what.rfind("bad.fll: ", 0), 0u) << c.name << ": " << what;
    for (const std::string& part : c.expected) {
      EXPECT_NE(what.find(part), std::string::npos) << c.name << ": '" << part << "' not in: " << what;
    }
    EXPECT_EQ(what.find("{at "), std::string::npos) << c.name << ": fuzzylite's source location leaked";
  }
}

TEST(FuzzyErrors, NanInputGivesInvalidZeroGains) {
  const FuzzyGainScheduler s = FuzzyGainScheduler::from_string(shipped());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Axis axis : {Axis::x, Axis::y}) {
    for (const auto& [e, de] : {std::pair{nan, 0.0}, std::pair{0.0, nan}, std::pair{nan, nan}}) {
      const Gains g = s.evaluate(axis, e, de);
      EXPECT_FALSE(g.valid);
      EXPECT_EQ(g.K_p, 0.0);
      EXPECT_EQ(g.K_d, 0.0);
    }
  }
  // A NaN on one axis leaves the other axis alone.
  const AxisGains both = s.evaluate(nan, 0.0, 1.0, 2.0);
  EXPECT_FALSE(both.x.valid);
  EXPECT_TRUE(both.y.valid);
  EXPECT_EQ(both.y.K_p, s.evaluate(Axis::y, 1.0, 2.0).K_p);
}

TEST(FuzzyErrors, MovedFromSchedulerIsInvalidNotACrash) {
  FuzzyGainScheduler a = FuzzyGainScheduler::from_string(shipped());
  const FuzzyGainScheduler b = std::move(a);
  EXPECT_TRUE(b.evaluate(Axis::x, 0.0, 0.0).valid);
  EXPECT_FALSE(a.evaluate(Axis::x, 0.0, 0.0).valid);  // NOLINT(bugprone-use-after-move)
}

}  // namespace
}  // namespace hexapod
