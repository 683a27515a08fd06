// Emulation of the Dynamixel RX-28/RX-64 position servos (docs/servo-model.md): what the simulated
// robot executes is what a real servo would do with the same goal and control table.
//   - goal and present position are 10-bit units over 300 deg (hexapod/servo/units.hpp),
//     through the joint's direction and zero offset; goals beyond the joint limits are clamped
//     to them (the servo's CW/CCW angle limit registers hold the joint limits);
//   - a command reaches the servo one bus latency after it was written;
//   - the position loop is the servo library's (hexapod/servo/position_loop.hpp, shared with the
//     bus emulator): compliance margin, slope and punch on the 10-bit error, torque limit, Moving
//     Speed profile, gear backlash; the motor's back-EMF (torque falling with speed, stall torque
//     / no-load speed) is the joint damping of the MJCF, integrated by MuJoCo.
// Allocation-free after construction.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hexapod/hw/hardware.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/servo/config.hpp"
#include "hexapod/servo/position_loop.hpp"

namespace hexapod::sim {

// q -> nearest position unit (0..1023) -> q. Non-finite q gives the centre's q.
std::uint16_t position_units(const JointSpec& joint, double q);
double units_position(const JointSpec& joint, std::uint16_t units);
inline double quantize_position(const JointSpec& joint, double q) { return units_position(joint, position_units(joint, q)); }

// The servo's own angle in continuous position units (no rounding, no clamping).
double servo_units(const JointSpec& joint, double q);

class ServoBank {
 public:
  // control: per servo type, the control table and backlash (robot.yaml servo_control, options).
  ServoBank(const RobotModel& robot, const servo::ServoControl& control, double latency);

  // All servos hold q (the power-up state of the simulation), torque on.
  void reset(const std::array<double, kJoints>& q);
  // Queues a goal written at time t (already checked finite); it takes effect at t + latency.
  // Returns false if the queue is full (the oldest command is then dropped).
  bool write(const hw::JointTargets& targets, double t);
  // One physics step at time t: applies due commands, runs each servo's loop on the joint's
  // position q and speed dq, returns joint torques.
  void step(double t, double dt, const std::array<double, kJoints>& q, const std::array<double, kJoints>& dq,
            std::array<double, kJoints>& torque);

  double goal(std::size_t k) const { return units_position(robot_.joint(k), goal_[k]); }
  // The profile's set-point, as q.
  double setpoint(std::size_t k) const;
  const servo::ControlTable& table(std::size_t k) const { return table_[k]; }
  const servo::MotorSpec& motor(std::size_t k) const { return motor_[k]; }
  bool torque_enabled() const { return torque_on_; }
  std::uint64_t clamped_goals() const { return clamped_; }

 private:
  struct Pending {
    double due = 0.0;
    std::array<std::uint16_t, kJoints> goal{};
    bool torque_on = true;
  };
  static constexpr std::size_t kQueue = 64;

  const RobotModel& robot_;
  double latency_;
  std::array<servo::ControlTable, kJoints> table_{};
  std::array<servo::MotorSpec, kJoints> motor_{};
  std::array<servo::LoopState, kJoints> loop_{};
  std::array<std::uint16_t, kJoints> goal_{};
  bool torque_on_ = true;
  std::array<Pending, kQueue> queue_{};
  std::size_t head_ = 0, size_ = 0;
  std::uint64_t clamped_ = 0;
};

}  // namespace hexapod::sim
