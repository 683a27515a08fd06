// One gateway per robot: two writers of a sensor stream alive at once are a conflict, a writer
// replaced by another (a restarted gateway) is not. Times are given, nothing waits.
#include <gtest/gtest.h>

#include "hexapod/supervisor/sensor_writers.hpp"

namespace hexapod::supervisor {
namespace {

constexpr double T = 0.02;

SensorWriters::Key key(std::uint8_t n) {
  SensorWriters::Key k{};
  k[0] = 0x01;
  k[11] = n;
  return k;
}

TEST(SensorWriters, OneWriterIsNeverAConflict) {
  SensorWriters w("joint_states");
  EXPECT_TRUE(w.sample(key(1), 0.0));  // new: name it
  w.name(key(1), "gateway A");
  for (int k = 1; k < 200; ++k) {
    EXPECT_FALSE(w.sample(key(1), k * T));
    EXPECT_FALSE(w.update(k * T));
  }
  EXPECT_FALSE(w.conflicted());
}

TEST(SensorWriters, TwoWritersInterleavedAreAConflictNamingBoth) {
  SensorWriters w("joint_states");
  w.sample(key(1), 0.0);
  w.name(key(1), "gateway A");
  w.sample(key(2), 0.01);
  w.name(key(2), "gateway B");
  EXPECT_FALSE(w.update(0.01));  // B alone after A: could still be a restart
  w.sample(key(1), 0.02);        // A again after B: both alive
  EXPECT_TRUE(w.update(0.02));
  EXPECT_TRUE(w.conflicted());
  EXPECT_EQ(w.describe(0.02), "2 joint_states writers: gateway A, gateway B");
}

TEST(SensorWriters, ARestartedGatewayReplacingTheOldOneIsNotAConflict) {
  SensorWriters w("imu");
  int k = 0;
  for (; k < 50; ++k) {
    w.sample(key(1), k * T);
    w.update(k * T);
  }
  // The old writer stops; the new one starts at once (no gap) and goes on alone.
  for (; k < 200; ++k) {
    w.sample(key(2), k * T);
    EXPECT_FALSE(w.update(k * T));
  }
  EXPECT_FALSE(w.conflicted());
}

TEST(SensorWriters, TheConflictEndsOnceOneWriterHasBeenAloneForTheWindow) {
  SensorWriters w("joint_states");
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += T) {
    w.sample(key(k % 2 == 0 ? 1 : 2), t);
    w.update(t);
  }
  ASSERT_TRUE(w.conflicted());
  // B is killed: A alone. The conflict lasts until B's last sample is a window old.
  const double b_last = t - T;
  for (; t < b_last + SensorWriters::kWindow - T; t += T) {
    w.sample(key(1), t);
    EXPECT_FALSE(w.update(t)) << t;
  }
  bool cleared = false;
  for (; t < b_last + SensorWriters::kWindow + 3 * T; t += T) {
    w.sample(key(1), t);
    cleared = w.update(t) || cleared;
  }
  EXPECT_TRUE(cleared);
  EXPECT_FALSE(w.conflicted());
}

TEST(SensorWriters, ASlowSecondWriterIsSeenThroughTheFastOne) {
  SensorWriters w("imu");
  bool conflicted = false;
  for (int k = 0; k < 100; ++k) {  // A at 50 Hz, B once a second: A's samples interleave with B's
    w.sample(key(1), k * T);
    if (k % 50 == 25) w.sample(key(2), k * T + 0.001);
    conflicted = w.update(k * T + 0.002) || conflicted;
  }
  EXPECT_TRUE(conflicted);
}

TEST(SensorWriters, ManyWritersOneAfterAnotherReuseTheOldestSlots) {
  SensorWriters w("joint_states");
  double t = 0.0;
  for (std::uint8_t n = 1; n < 3 * SensorWriters::kCapacity; ++n)  // restart after restart
    for (int k = 0; k < 10; ++k, t += T) {
      w.sample(key(n), t);
      EXPECT_FALSE(w.update(t));
    }
  EXPECT_FALSE(w.conflicted());
}

}  // namespace
}  // namespace hexapod::supervisor
