// Our inference against fuzzylite's Engine::process() on the same FLL: the shipped rule base on
// a dense grid (including points beyond the ranges and within macheps of every breakpoint),
// and a variant that exercises the remaining code paths (Trapezoid, both Ramp directions,
// heights, rule weights, single-proposition rules, unlocked inputs, default values).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fuzzy_test_util.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod {
namespace {

using test::close;
using test::Reference;

constexpr double kRel = 1e-9;

struct Mismatches {
  std::size_t points = 0, bad = 0;
  double max_rel = 0.0;
  void add(double ours, double ref) {
    ++points;
    if (!close(ours, ref, kRel)) ++bad;
    max_rel = std::max(max_rel, std::abs(ours - ref) / std::max(std::abs(ref), 1e-12));
  }
};

std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> v;
  for (double x = lo; x <= hi + 1e-9; x += step) v.push_back(std::round(x / step) * step);
  return v;
}

// Breakpoints of the shipped file and points just inside / outside macheps (1e-6) of them.
std::vector<double> near(const std::vector<double>& breakpoints) {
  std::vector<double> v;
  for (double b : breakpoints) {
    for (double d : {-2e-6, -9e-7, -1e-7, 0.0, 1e-7, 9e-7, 2e-6}) v.push_back(b + d);
  }
  return v;
}

TEST(FuzzyVsFuzzylite, ShippedRuleBaseOnADenseGrid) {
  const std::string fll = test::read_text(test::kFllPath);
  const FuzzyGainScheduler ours = FuzzyGainScheduler::from_string(fll);
  Reference ref(fll);

  std::vector<double> es = grid(-50.0, 50.0, 0.5);
  std::vector<double> des = grid(-250.0, 250.0, 2.5);
  for (double b : near({-40, -20, 0, 20, 40})) es.push_back(b);
  for (double b : near({-200, -100, 0, 100, 200})) des.push_back(b);

  Mismatches m;
  std::size_t invalid = 0;
  for (double e : es) {
    for (double de : des) {
      // The y axis gets other values than x, so a leak between the axes would show.
      const double e_y = -0.6 * e + 3.0, de_y = 0.8 * de - 17.0;
      const Reference::Out r = ref.process(e, de, e_y, de_y);
      const AxisGains g = ours.evaluate(e, de, e_y, de_y);
      invalid += !g.x.valid + !g.y.valid;
      m.add(g.x.K_p, r.K_p_x);
      m.add(g.x.K_d, r.K_d_x);
      m.add(g.y.K_p, r.K_p_y);
      m.add(g.y.K_d, r.K_d_y);
    }
  }
  EXPECT_EQ(invalid, 0u);
  EXPECT_EQ(m.bad, 0u) << "of " << m.points << " outputs; max relative difference " << m.max_rel;
  EXPECT_GT(m.points, 4u * 200u * 200u);
  RecordProperty("max_relative_difference", std::to_string(m.max_rel));
  std::printf("shipped FLL: %zu outputs compared, max relative difference %.3g\n", m.points, m.max_rel);
}

// Every construct the loader accepts, in one engine.
const char* kVariant = R"FLL(
Engine: variant
InputVariable: e_x
  range: -30 30
  lock-range: false
  term: N Trapezoid -30 -30 -15 -5
  term: Z Triangle -10 0 10 0.8
  term: P Ramp 5 25
InputVariable: de_x
  range: -100 100
  lock-range: true
  term: N Ramp 0 -100
  term: Z Trapezoid -60 -20 20 60
  term: P Ramp 0 100
InputVariable: e_y
  range: -10 10
  lock-range: true
  term: LOW Triangle -10 -10 0
  term: HIGH Triangle 0 10 10
InputVariable: de_y
  range: -1 1
  lock-range: false
  term: ANY Trapezoid -1 -0.5 0.5 1 0.6
OutputVariable: K_p_x
  range: 0 1
  lock-range: true
  aggregation: Maximum
  defuzzifier: Centroid 57
  default: 0.123
  lock-previous: false
  term: L Triangle 0 0 0.5
  term: M Trapezoid 0.2 0.4 0.6 0.8
  term: H Triangle 0.5 1 1
OutputVariable: K_d_x
  range: 0 0.2
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: L Ramp 0.1 0
  term: H Ramp 0.1 0.2 0.9
OutputVariable: K_p_y
  range: -1 3
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: A Triangle -1 0 1
  term: B Triangle 1 2 3
OutputVariable: K_d_y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 10
  default: 0.05
  term: A Trapezoid 0 0.1 0.3 0.4
RuleBlock: x
  conjunction: Minimum
  implication: Minimum
  activation: General
  rule: if e_x is Z then K_p_x is H with 0.7
  rule: if e_x is N and de_x is N then K_p_x is M and K_d_x is L
  rule: if e_x is N and de_x is Z then K_p_x is H and K_d_x is L with 0.4
  rule: if e_x is P and de_x is Z then K_p_x is L and K_d_x is H
  rule: if de_x is P then K_d_x is H with 0.5
  rule: if de_x is P and e_x is P and de_x is P then K_p_x is M
RuleBlock: y
  conjunction: Minimum
  implication: Minimum
  rule: if e_y is LOW then K_p_y is A
  rule: if e_y is HIGH and de_y is ANY then K_p_y is B and K_d_y is A
RuleBlock: off
  enabled: false
  conjunction: Minimum
  implication: Minimum
  rule: if e_x is Z then K_p_x is L
)FLL";

TEST(FuzzyVsFuzzylite, VariantCoversTrapezoidRampHeightsWeightsAndDefaults) {
  const FuzzyGainScheduler ours = FuzzyGainScheduler::from_string(kVariant, "variant");
  Reference ref(kVariant);

  Mismatches m;
  std::size_t invalid_x = 0, invalid_y = 0, validity_mismatch = 0;
  const std::vector<double> unit = grid(-1.5, 1.5, 0.01);
  for (double u : unit) {
    for (double w : unit) {
      const double e_x = 40.0 * u, de_x = 130.0 * w, e_y = 13.0 * w, de_y = 1.4 * u;
      const Reference::Out r = ref.process(e_x, de_x, e_y, de_y);
      const AxisGains g = ours.evaluate(e_x, de_x, e_y, de_y);
      // Our contract: a NaN gain (fuzzylite's `default: nan` when nothing fires) gives
      // valid = false and both gains zero; otherwise the values must agree.
      const bool ref_x = std::isfinite(r.K_p_x) && std::isfinite(r.K_d_x);
      const bool ref_y = std::isfinite(r.K_p_y) && std::isfinite(r.K_d_y);
      invalid_x += !ref_x;
      invalid_y += !ref_y;
      validity_mismatch += (g.x.valid != ref_x) + (g.y.valid != ref_y);
      m.add(g.x.K_p, ref_x ? r.K_p_x : 0.0);
      m.add(g.x.K_d, ref_x ? r.K_d_x : 0.0);
      m.add(g.y.K_p, ref_y ? r.K_p_y : 0.0);
      m.add(g.y.K_d, ref_y ? r.K_d_y : 0.0);
    }
  }
  EXPECT_EQ(validity_mismatch, 0u);
  EXPECT_EQ(m.bad, 0u) << "of " << m.points << "; max relative difference " << m.max_rel;
  // The grid reaches the no-rule-fires region of both axes (unlocked e_x, de_y beyond range).
  EXPECT_GT(invalid_x, 0u);
  EXPECT_GT(invalid_y, 0u);
  const std::size_t axis_evaluations = 2 * unit.size() * unit.size();
  EXPECT_LT(invalid_x + invalid_y, axis_evaluations / 2);
}

TEST(FuzzyVsFuzzylite, VariantUsesFiniteDefaultWhenNoRuleFires) {
  // e_x beyond its unlocked range fires no K_p_x rule; de_x = 50 fires "de_x is P".
  const FuzzyGainScheduler ours = FuzzyGainScheduler::from_string(kVariant, "variant");
  Reference ref(kVariant);
  const Reference::Out r = ref.process(-35.0, 50.0, 0.0, 0.0);
  const Gains g = ours.evaluate(Axis::x, -35.0, 50.0);
  EXPECT_EQ(r.K_p_x, ref.output(0).getDefaultValue());
  EXPECT_TRUE(g.valid);
  EXPECT_EQ(g.K_p, r.K_p_x);
  EXPECT_TRUE(close(g.K_d, r.K_d_x));
}

}  // namespace
}  // namespace hexapod
