// q (rad) <-> servo units with each joint's direction and zero offset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hexapod/servo/units.hpp"

namespace dx = hexapod::servo;

namespace {
hexapod::JointSpec joint(int direction, double zero_offset_deg) {
  hexapod::JointSpec j;
  j.direction = direction;
  j.zero_offset = zero_offset_deg * hexapod::kPi / 180.0;
  return j;
}
double deg(double d) { return d * hexapod::kPi / 180.0; }
}  // namespace

TEST(DynamixelUnits, CentreAndEndsOfTheRange) {
  const auto j = joint(1, 0);
  EXPECT_EQ(dx::q_to_units(j, 0.0).units, 512);
  // 1023 units span 300 deg (3.41 units per degree).
  EXPECT_EQ(dx::q_to_units(j, deg(149.0)).units, 512 + static_cast<int>(std::lround(149.0 * 1023.0 / 300.0)));
  // The centre 512 is half a unit off the middle of 0..1023: -150 deg is 0.5, which rounds to 1.
  EXPECT_EQ(dx::q_to_units(j, deg(-150.0)).units, 1);
  EXPECT_EQ(dx::q_to_units(j, deg(-150.1)).units, 0);
  EXPECT_EQ(dx::q_to_units(j, deg(-150.1)).status, dx::ConvertStatus::kOk);
  EXPECT_EQ(dx::q_to_units(j, deg(90.0)).units, 819);  // 512 + 90 * 3.41 = 818.9
}

TEST(DynamixelUnits, DirectionAndZeroOffset) {
  const auto j = joint(-1, 10.0);
  // servo angle = -q + 10 deg: q = 10 deg puts the servo at its centre.
  EXPECT_EQ(dx::q_to_units(j, deg(10.0)).units, 512);
  EXPECT_EQ(dx::q_to_units(j, deg(40.0)).units, 512 - static_cast<int>(std::lround(30.0 * 1023.0 / 300.0)));
  EXPECT_NEAR(dx::units_to_q(j, 512), deg(10.0), 1e-12);
}

TEST(DynamixelUnits, RoundTripWithinHalfAUnit) {
  for (int direction : {1, -1}) {
    const auto j = joint(direction, -7.5);
    for (double q = -2.0; q <= 2.0; q += 0.01) {
      const auto u = dx::q_to_units(j, q);
      ASSERT_EQ(u.status, dx::ConvertStatus::kOk);
      EXPECT_LE(std::fabs(dx::units_to_q(j, u.units) - q), 0.5 / dx::kUnitsPerRad + 1e-12);
    }
  }
}

TEST(DynamixelUnits, ClampingIsReported) {
  const auto j = joint(1, 0);
  const auto hi = dx::q_to_units(j, deg(170.0));
  EXPECT_EQ(hi.units, 1023);
  EXPECT_EQ(hi.status, dx::ConvertStatus::kClamped);
  const auto lo = dx::q_to_units(j, deg(-170.0));
  EXPECT_EQ(lo.units, 0);
  EXPECT_EQ(lo.status, dx::ConvertStatus::kClamped);
}

TEST(DynamixelUnits, NotFiniteIsRefused) {
  const auto j = joint(1, 0);
  EXPECT_EQ(dx::q_to_units(j, std::numeric_limits<double>::quiet_NaN()).status, dx::ConvertStatus::kNotFinite);
  EXPECT_EQ(dx::q_to_units(j, std::numeric_limits<double>::infinity()).status, dx::ConvertStatus::kNotFinite);
}

TEST(DynamixelUnits, SignMagnitudeSpeedAndLoad) {
  const auto j = joint(-1, 0);
  EXPECT_EQ(dx::signed_magnitude(100), 100);
  EXPECT_EQ(dx::signed_magnitude(0x400 | 100), -100);
  EXPECT_NEAR(dx::speed_to_dq(j, 0x400 | 100), 100 * dx::kMovingSpeedUnitRadS, 1e-12);  // CW, reversed joint
  EXPECT_NEAR(dx::load_to_fraction(j, 1023), -1.0, 1e-12);
  EXPECT_EQ(dx::dq_to_moving_speed(0.0), 1);  // never 0, which would mean "full speed"
  EXPECT_EQ(dx::dq_to_moving_speed(100.0), 1023);
}
