#include "hexapod/sim/servo.hpp"

#include <algorithm>
#include <cmath>

#include "hexapod/core/units.hpp"
#include "hexapod/servo/units.hpp"
#include "hexapod/sim/errors.hpp"

namespace hexapod::sim {

// One conversion for the simulated and the real servo (hexapod/servo/units.hpp).
std::uint16_t position_units(const JointSpec& joint, double q) { return servo::q_to_units(joint, q).units; }
double units_position(const JointSpec& joint, std::uint16_t units) { return servo::units_to_q(joint, units); }
double servo_units(const JointSpec& joint, double q) { return servo::q_to_servo_units(joint, q); }

ServoBank::ServoBank(const RobotModel& robot, const servo::ServoControl& control, double latency)
    : robot_(robot), latency_(latency) {
  if (!(std::isfinite(latency) && latency >= 0.0)) throw SimError("servo bus latency must be >= 0 s");
  try {
    servo::validate(control);
  } catch (const servo::ConfigError& e) {
    throw SimError(e.what());
  }
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot.joint(k);
    if (j.direction != 1 && j.direction != -1) throw SimError("joint " + j.name + ": direction must be +1 or -1");
    const servo::ServoSettings& s = j.servo == ServoType::RX64 ? control.rx64 : control.rx28;
    table_[k] = s.table;
    motor_[k] = servo::MotorSpec{j.max_torque, j.max_velocity, deg_to_rad(s.backlash_deg)};
    if (const char* why = servo::check(motor_[k]); *why != '\0') throw SimError("joint " + j.name + ": " + why);
  }
}

double ServoBank::setpoint(std::size_t k) const {
  return servo::servo_units_to_q(robot_.joint(k), loop_[k].setpoint);
}

void ServoBank::reset(const std::array<double, kJoints>& q) {
  for (std::size_t k = 0; k < kJoints; ++k) {
    goal_[k] = position_units(robot_.joint(k), q[k]);
    servo::hold(servo_units(robot_.joint(k), q[k]), loop_[k]);
  }
  torque_on_ = true;
  head_ = size_ = 0;
}

bool ServoBank::write(const hw::JointTargets& targets, double t) {
  bool room = true;
  if (size_ == kQueue) {  // drop the oldest: the bus delivers the latest goal
    head_ = (head_ + 1) % kQueue;
    --size_;
    room = false;
  }
  Pending& p = queue_[(head_ + size_) % kQueue];
  p.due = t + latency_;
  p.torque_on = targets.torque_enable;
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot_.joint(k);
    const double clamped = std::clamp(targets.position[k], j.lower, j.upper);
    if (clamped != targets.position[k]) ++clamped_;
    p.goal[k] = position_units(j, clamped);
  }
  ++size_;
  return room;
}

void ServoBank::step(double t, double dt, const std::array<double, kJoints>& q, const std::array<double, kJoints>& dq,
                     std::array<double, kJoints>& torque) {
  // Half a step of tolerance so that a command due exactly at a step boundary applies there.
  while (size_ > 0 && queue_[head_].due <= t + 0.5 * dt) {
    const Pending& p = queue_[head_];
    goal_ = p.goal;
    if (p.torque_on && !torque_on_) {  // torque back on: hold where it is
      for (std::size_t k = 0; k < kJoints; ++k) servo::hold(servo_units(robot_.joint(k), q[k]), loop_[k]);
    }
    torque_on_ = p.torque_on;
    head_ = (head_ + 1) % kQueue;
    --size_;
  }
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot_.joint(k);
    const double present = servo_units(j, q[k]);
    if (!torque_on_) {
      servo::hold(present, loop_[k]);
      torque[k] = 0.0;
      continue;
    }
    const double speed = j.direction * dq[k] * servo::kUnitsPerRad;
    torque[k] = j.direction * servo::loaded_step(table_[k], motor_[k], goal_[k], present, speed, dt, loop_[k]);
  }
}

}  // namespace hexapod::sim
