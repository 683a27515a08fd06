// The project's one percentile rule (core/percentile.hpp): nearest rank.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hexapod/core/percentile.hpp"

namespace hexapod {
namespace {

TEST(Percentile, NearestRankOfSamples) {
  const std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_EQ(percentile(v, 0.5), 3.0);   // rank 3 of 5: the median
  EXPECT_EQ(percentile(v, 1.0), 5.0);   // the maximum
  EXPECT_EQ(percentile(v, 0.01), 1.0);  // rank 1
  EXPECT_EQ(percentile(v, 0.8), 4.0);   // rank 4 exactly, not 5
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  const std::vector<int> hundred = [] {
    std::vector<int> h;
    for (int i = 1; i <= 100; ++i) h.push_back(i);
    return h;
  }();
  EXPECT_EQ(percentile_of_sorted(hundred, 0.99), 99);
}

TEST(Percentile, TheBinOfAHistogramHoldsTheSameRank) {
  const std::array<int, 4> bins{1, 2, 0, 2};  // samples: one in bin 0, two in 1, two in 3
  EXPECT_EQ(percentile_bin(bins, 5, 0.2), 0u);
  EXPECT_EQ(percentile_bin(bins, 5, 0.5), 1u);  // rank 3
  EXPECT_EQ(percentile_bin(bins, 5, 0.8), 3u);  // rank 4
  EXPECT_EQ(percentile_bin(bins, 5, 1.0), 3u);
}

}  // namespace
}  // namespace hexapod
