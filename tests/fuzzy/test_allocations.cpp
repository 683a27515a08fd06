// evaluate() runs in the control tick: it must not touch the heap. fuzzylite's process() does
// (each fired rule appends an Activated term), which also shows the counter works.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "fuzzy_test_util.hpp"
#include "hexapod/fuzzy/gain_scheduler.hpp"

namespace hexapod {
namespace {

TEST(FuzzyAllocations, EvaluateAllocatesNothing) {
  const std::string fll = test::read_text(test::kFllPath);
  const FuzzyGainScheduler s = FuzzyGainScheduler::from_string(fll);
  double sink = 0.0;
  test::alloc_counting(true);
  for (double e = -50.0; e <= 50.0; e += 2.5) {
    for (double de = -250.0; de <= 250.0; de += 12.5) {
      const AxisGains g = s.evaluate(e, de, -e, 0.5 * de);
      const Gains x = s.evaluate(Axis::x, e, de);
      sink += g.x.K_p + g.y.K_d + x.K_p;
    }
  }
  test::alloc_counting(false);
  EXPECT_EQ(test::allocations(), 0u);
  EXPECT_GT(sink, 0.0);
}

TEST(FuzzyAllocations, CounterSeesFuzzylitesAllocations) {
  test::Reference ref(test::read_text(test::kFllPath));
  test::alloc_counting(true);
  ref.process(5.0, 10.0, -5.0, -10.0);
  test::alloc_counting(false);
  EXPECT_GT(test::allocations(), 0u);
}

}  // namespace
}  // namespace hexapod
