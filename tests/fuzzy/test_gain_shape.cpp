// The shipped rule base has the shape Sect. 3.3 and Remark 2 ask for: gains largest at zero
// error, falling as |e| grows, symmetric in the signs; PB at the top of the linear gain sweep's
// stable band (16x the paper's small set) and PSS a third of it (config/fuzzy_pd.fll);
// and an output surface delta_theta = K_p e + K_d de (Fig. 21) that is
// nonlinear, bounded and continuous.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fuzzy_test_util.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod {
namespace {

// The paper's linear PD gain sets (Sect. 4.2), same units as our gains.
struct Linear {
  double K_p, K_d;
};
constexpr Linear kSmall[2] = {{0.2, 0.05}, {0.3, 0.05}};  // x, y
constexpr Linear kLarge[2] = {{0.2, 0.05}, {0.5, 0.05}};

class GainShape : public ::testing::TestWithParam<Axis> {
 protected:
  GainShape()
      : fll_(test::read_text(test::kFllPath)),
        scheduler_(FuzzyGainScheduler::from_string(fll_)),
        ref_(fll_) {}

  int index() const { return GetParam() == Axis::x ? 0 : 1; }
  // Input ranges from the file itself, through fuzzylite.
  double e_max() const { return ref_.input(2 * index()).getMaximum(); }
  double de_max() const { return ref_.input(2 * index() + 1).getMaximum(); }
  Gains at(double e, double de) const { return scheduler_.evaluate(GetParam(), e, de); }

  std::string fll_;
  FuzzyGainScheduler scheduler_;
  test::Reference ref_;
};

// Each gain falls with the input it multiplies in Eqs. 13-14: K_p never grows with |e| and is
// strictly below its e = 0 value for any e != 0, whatever de; K_d likewise with |de|.
TEST_P(GainShape, KpFallsWithTheErrorKdWithTheRate) {
  const double step_e = e_max() / 160.0, step_de = de_max() / 160.0;
  std::size_t rises = 0, not_below = 0, lines = 0;
  for (double de = -de_max(); de <= de_max() + 1e-9; de += de_max() / 40.0) {
    ++lines;
    const double at_zero = at(0.0, de).K_p;
    double previous = at_zero;
    for (double e = step_e; e <= 1.25 * e_max() + 1e-9; e += step_e) {
      const double K_p = at(e, de).K_p;
      rises += K_p > previous + 1e-12;
      not_below += !(K_p < at_zero);
      previous = K_p;
    }
  }
  for (double e = -e_max(); e <= e_max() + 1e-9; e += e_max() / 40.0) {
    ++lines;
    const double at_zero = at(e, 0.0).K_d;
    double previous = at_zero;
    for (double de = step_de; de <= 1.25 * de_max() + 1e-9; de += step_de) {
      const double K_d = at(e, de).K_d;
      rises += K_d > previous + 1e-12;
      not_below += !(K_d < at_zero);
      previous = K_d;
    }
  }
  EXPECT_EQ(rises, 0u);
  EXPECT_EQ(not_below, 0u);
  EXPECT_EQ(lines, 2u * 81u);
}

// Both gains are largest at e = de = 0 and smaller at the range ends of either input. Along the
// input a gain does not multiply, the table has plateaus (four consequent terms cannot fall
// strictly in two inputs) on which max-min inference ripples: bounded here by 2% of the span.
TEST_P(GainShape, BothGainsLargestAtZeroAndSmallerAtTheRangeEnds) {
  const Gains zero = at(0.0, 0.0), corner = at(e_max(), de_max());
  const double ripple_p = 0.02 * (zero.K_p - corner.K_p), ripple_d = 0.02 * (zero.K_d - corner.K_d);
  std::size_t above_zero = 0, not_smaller_at_end = 0, ripples = 0;
  for (double de = -de_max(); de <= de_max() + 1e-9; de += de_max() / 40.0) {
    for (double e = -e_max(); e <= e_max() + 1e-9; e += e_max() / 80.0) {
      const Gains g = at(e, de);
      above_zero += (g.K_p > zero.K_p + 1e-12) + (g.K_d > zero.K_d + 1e-12);
      ripples += (g.K_d > at(0.0, de).K_d + ripple_d) + (g.K_p > at(e, 0.0).K_p + ripple_p);
    }
    not_smaller_at_end += !(at(e_max(), de).K_d < at(0.0, de).K_d);
    not_smaller_at_end += !(at(-e_max(), de).K_d < at(0.0, de).K_d);
  }
  for (double e = -e_max(); e <= e_max() + 1e-9; e += e_max() / 40.0) {
    not_smaller_at_end += !(at(e, de_max()).K_p < at(e, 0.0).K_p);
    not_smaller_at_end += !(at(e, -de_max()).K_p < at(e, 0.0).K_p);
  }
  EXPECT_EQ(above_zero, 0u);
  EXPECT_EQ(not_smaller_at_end, 0u);
  EXPECT_EQ(ripples, 0u);
}

TEST_P(GainShape, SymmetricInTheSignsOfErrorAndRate) {
  double worst = 0.0;
  for (double e = 0.0; e <= 1.2 * e_max(); e += e_max() / 64.0) {
    for (double de = 0.0; de <= 1.2 * de_max(); de += de_max() / 32.0) {
      const Gains g = at(e, de);
      for (const Gains& mirror : {at(-e, de), at(e, -de), at(-e, -de)}) {
        worst = std::max({worst, std::abs(mirror.K_p - g.K_p), std::abs(mirror.K_d - g.K_d)});
      }
    }
  }
  EXPECT_LE(worst, 1e-12);
}

// Remark 2 against the sweep (docs/experiments.md): near zero error the gains approach 16x the
// small set (the stable band's top), far from it a third of that; never above 16x, where the
// linear loop starts to oscillate on the modelled servos.
TEST_P(GainShape, PbNearTheTopOfTheStableSweepPssAThirdOfIt) {
  const Gains zero = at(0.0, 0.0);                // ZO, ZO -> PB
  const Gains big = at(e_max(), de_max());         // PB, PB -> PSS
  EXPECT_GT(zero.K_p, 10.0 * kSmall[index()].K_p);
  EXPECT_LE(zero.K_p, 1.01 * 16.0 * kSmall[index()].K_p);
  EXPECT_GT(zero.K_d, 10.0 * kSmall[index()].K_d);
  EXPECT_LE(zero.K_d, 1.01 * 16.0 * kSmall[index()].K_d);
  EXPECT_LT(big.K_p, 0.5 * zero.K_p);
  EXPECT_LT(big.K_d, 0.5 * zero.K_d);
  EXPECT_GT(big.K_p, kLarge[index()].K_p);
}

TEST_P(GainShape, SaturatesBeyondTheInputRanges) {
  const Gains end = at(e_max(), -de_max());
  const Gains beyond = at(10.0 * e_max(), -1e9);
  const Gains infinite = at(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(beyond.valid);
  EXPECT_EQ(beyond.K_p, end.K_p);
  EXPECT_EQ(beyond.K_d, end.K_d);
  EXPECT_TRUE(infinite.valid);
  EXPECT_EQ(infinite.K_p, end.K_p);
  EXPECT_EQ(infinite.K_d, end.K_d);
}

// Fig. 21: delta_theta = K_p e + K_d de over the input ranges.
TEST_P(GainShape, OutputSurfaceIsNonlinearBoundedAndContinuous) {
  const auto delta_theta = [&](double e, double de) {
    const Gains g = at(e, de);
    return g.K_p * e + g.K_d * de;
  };
  // Nonlinear: the effective gain delta_theta / e at de = 0 falls strictly with |e| (a linear
  // PD has the same ratio everywhere).
  double previous_ratio = delta_theta(1e-3, 0.0) / 1e-3;
  for (double e = e_max() / 8.0; e <= e_max() + 1e-9; e += e_max() / 8.0) {
    const double ratio = delta_theta(e, 0.0) / e;
    EXPECT_LT(ratio, previous_ratio) << "e = " << e;
    previous_ratio = ratio;
  }
  // Remark 2 against the linear PD of Fig. 21b with the sweep's top gains (16x the small set):
  // as much output near the ideal COG, less than half of it at the range ends.
  const Linear small = kSmall[index()];
  const Linear top{16.0 * small.K_p, 16.0 * small.K_d};
  const double e_small = e_max() / 20.0, de_small = de_max() / 20.0;
  EXPECT_GT(delta_theta(e_small, de_small), 0.9 * (top.K_p * e_small + top.K_d * de_small));
  EXPECT_LT(delta_theta(e_max(), de_max()), 0.5 * (top.K_p * e_max() + top.K_d * de_max()));
  // A larger error never gets a smaller correction (the gain falls, the output does not):
  // along e at de = 0 and along de at e = 0.
  double previous = 0.0;
  for (double e = e_max() / 64.0; e <= e_max() + 1e-9; e += e_max() / 64.0) {
    const double out = delta_theta(e, 0.0);
    EXPECT_GT(out, previous) << "e = " << e;
    previous = out;
  }
  previous = 0.0;
  for (double de = de_max() / 64.0; de <= de_max() + 1e-9; de += de_max() / 64.0) {
    const double out = delta_theta(0.0, de);
    EXPECT_GT(out, previous) << "de = " << de;
    previous = out;
  }

  // Bounded by the largest gains of the output ranges times the input range ends, and
  // continuous: on a grid of N x N cells no step between neighbours exceeds ten times the mean
  // step along that direction (a jump between table cells, e.g. crisp premises, would be
  // about a hundred times it).
  const double bound = ref_.output(2 * index()).getMaximum() * e_max() +
                       ref_.output(2 * index() + 1).getMaximum() * de_max();
  constexpr int N = 200;
  std::vector<double> z((N + 1) * (N + 1));
  const auto e_of = [&](int i) { return -e_max() + 2.0 * e_max() * i / N; };
  const auto de_of = [&](int j) { return -de_max() + 2.0 * de_max() * j / N; };
  double max_abs = 0.0;
  for (int i = 0; i <= N; ++i) {
    for (int j = 0; j <= N; ++j) {
      z[i * (N + 1) + j] = delta_theta(e_of(i), de_of(j));
      max_abs = std::max(max_abs, std::abs(z[i * (N + 1) + j]));
    }
  }
  EXPECT_LE(max_abs, bound);
  EXPECT_GT(max_abs, 0.25 * bound);
  double sum_e = 0.0, max_e = 0.0, sum_de = 0.0, max_de = 0.0;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      const double d_e = std::abs(z[(i + 1) * (N + 1) + j] - z[i * (N + 1) + j]);
      const double d_de = std::abs(z[i * (N + 1) + j + 1] - z[i * (N + 1) + j]);
      sum_e += d_e;
      sum_de += d_de;
      max_e = std::max(max_e, d_e);
      max_de = std::max(max_de, d_de);
    }
  }
  const double mean_e = sum_e / (N * N), mean_de = sum_de / (N * N);
  EXPECT_LE(max_e, 10.0 * mean_e) << "mean step " << mean_e;
  EXPECT_LE(max_de, 10.0 * mean_de) << "mean step " << mean_de;
  std::printf("axis %c: |delta_theta| <= %.3f deg/s (bound %.3f); max/mean step along e %.2f, de %.2f\n",
              index() == 0 ? 'x' : 'y', max_abs, bound, max_e / mean_e, max_de / mean_de);
}

INSTANTIATE_TEST_SUITE_P(BothAxes, GainShape, ::testing::Values(Axis::x, Axis::y),
                         [](const auto& p) { return p.param == Axis::x ? "x" : "y"; });

}  // namespace
}  // namespace hexapod
