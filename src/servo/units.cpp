#include "hexapod/servo/units.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod::servo {

const char* to_string(ConvertStatus s) {
  switch (s) {
    case ConvertStatus::kOk: return "ok";
    case ConvertStatus::kClamped: return "clamped to the servo range 0..1023";
    case ConvertStatus::kNotFinite: return "not finite";
  }
  return "unknown";
}

double q_to_servo_units(const JointSpec& joint, double q) {
  return kCentrePosition + (joint.direction * q + joint.zero_offset) * kUnitsPerRad;
}

double servo_units_to_q(const JointSpec& joint, double units) {
  const double servo_angle = (units - kCentrePosition) / kUnitsPerRad;
  // direction is +1 or -1, so dividing by it is multiplying by it.
  return joint.direction * (servo_angle - joint.zero_offset);
}

PositionUnits q_to_units(const JointSpec& joint, double q) {
  PositionUnits r;
  const double raw = std::round(q_to_servo_units(joint, q));
  if (!std::isfinite(raw)) {
    r.status = ConvertStatus::kNotFinite;
    return r;  // units stays at the centre but must not be used
  }
  if (raw < 0.0 || raw > kMaxPosition) r.status = ConvertStatus::kClamped;
  r.units = static_cast<std::uint16_t>(std::clamp(raw, 0.0, double{kMaxPosition}));
  return r;
}

double units_to_q(const JointSpec& joint, std::uint16_t units) {
  return servo_units_to_q(joint, static_cast<double>(units));
}

double speed_to_dq(const JointSpec& joint, std::uint16_t raw) {
  return joint.direction * signed_magnitude(raw) * kMovingSpeedUnitRadS;
}

double load_to_fraction(const JointSpec& joint, std::uint16_t raw) {
  return joint.direction * signed_magnitude(raw) / 1023.0;
}

std::uint16_t dq_to_moving_speed(double dq) {
  if (!std::isfinite(dq) || dq <= 0.0) return 1;
  const double units = std::round(dq / kMovingSpeedUnitRadS);
  return static_cast<std::uint16_t>(std::clamp(units, 1.0, 1023.0));
}

}  // namespace hexapod::servo
