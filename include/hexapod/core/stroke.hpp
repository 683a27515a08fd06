// The stroke of a walk (gait.hpp): the body's planar motion while a support foot goes from +1/2
// to -1/2 of it. A foot at fraction u of a stroke xi is at exp(u xi) p_n.
#pragma once

#include <cstdint>

#include "hexapod/core/kinematics.hpp"

namespace hexapod {

enum class GaitKind : std::uint8_t { kTripod = 0, kRipple = 1, kWave = 2 };
const char* to_string(GaitKind g);

// A planar twist (m, m, rad) in {0}.
struct Stroke {
  double dx = 0.0, dy = 0.0, dpsi = 0.0;
};
// exp(u xi) applied to p (z unchanged): where a foot with neutral position p is at fraction u.
Vec3 foot_on_stroke(const Stroke& xi, const Vec3& p, double u);

}  // namespace hexapod
