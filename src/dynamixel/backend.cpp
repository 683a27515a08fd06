// The backend's life cycle: construction, start-up (ports, IMU set-up, pings, control table),
// the cycle's read() and write(), and stop() through the safe pose.
#include "backend_internal.hpp"

#include "hexapod/core/kinematics.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace hexapod::dynamixel {

using hw::DiagLevel;
using hw::DiagStatus;
using hw::HwResult;

DynamixelBackend::DynamixelBackend(const RobotModel& model, DynamixelOptions options)
    : model_(model), options_(std::move(options)), imu_(options_.imu_stale_timeout) {
  servos_.resize(kJoints);
  for (std::size_t k = 0; k < kJoints; ++k) {
    servos_[k].joint = &model_.joint(k);
    servos_[k].id = static_cast<std::uint8_t>(model_.joint(k).servo_id);
  }
  if (options_.safe_pose) {
    safe_pose_ = options_.safe_pose;
  } else {
    // Default safe pose: the standing pose lowered until the chest rests near the ground.
    RobotModel low = model_;
    low.gait.stance_height = options_.rest_height;
    JointVector q{};
    if (standing_pose(low, q) == IkStatus::kOk) safe_pose_ = q;
  }
  options_.retries = std::max(0, options_.retries);
  options_.status_every = std::max(1, options_.status_every);
  options_.dead_after = std::max(1, options_.dead_after);
  options_.probe_every = std::max(1, options_.probe_every);
}

DynamixelBackend::~DynamixelBackend() {
  if (started_) stop();
}

std::unique_ptr<DynamixelBackend> make_dynamixel_backend(const RobotModel& model,
                                                         const DynamixelOptions& options) {
  return std::make_unique<DynamixelBackend>(model, options);
}

void DynamixelBackend::close_ports() {
  bus_.reset();
  imu_port_.reset();
  started_ = false;
  set_torque(false);  // nothing is known of a closed bus
}

bool DynamixelBackend::torque_on() const {
  return std::any_of(servos_.begin(), servos_.end(), [](const Servo& s) { return s.present && s.torque; });
}

bool DynamixelBackend::all_torque_on() const {
  return std::all_of(servos_.begin(), servos_.end(), [](const Servo& s) { return !s.present || s.torque; });
}

void DynamixelBackend::set_torque(bool on) {
  for (auto& s : servos_) s.torque = on;
}

HwResult DynamixelBackend::start() {
  if (started_) return HwResult::kOk;
  missing_.clear();
  torque_found_ = false;
  std::string err;
  bus_ = serial::SerialPort::open(options_.servo_port, {options_.servo_baud, options_.low_latency}, err);
  if (!bus_) {
    last_error_ = err;
    return HwResult::kClosed;
  }
  if (const HwResult r = open_imu(); r != HwResult::kOk) return r;
  if (options_.return_delay_us >= 0) {
    const auto units = static_cast<std::uint8_t>(std::min(254, options_.return_delay_us / 2));
    Packet p;
    build_write(kBroadcastId, reg::kReturnDelayTime, &units, 1, p);
    if (send(p) == Tx::kClosed) {
      close_ports();
      return HwResult::kClosed;
    }
  }
  // Two passes: a servo that did not answer is pinged once more after a pause. The first
  // transactions after the port opens can wait tens of milliseconds for a CPU while the services'
  // real-time threads start up (48 ms without a byte moving measured on the emulated bus, where
  // the pty's kernel worker is not real-time; a USB serial adapter's is not either).
  for (auto& s : servos_) s.present = false;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      if (std::none_of(servos_.begin(), servos_.end(), [](const Servo& s) { return !s.present; })) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& s : servos_) {
      if (s.present) continue;
      Packet p;
      build_ping(s.id, p);
      Frame reply;
      const Tx tx = transact(s, p, 0, reply);
      if (tx == Tx::kClosed) {
        close_ports();
        return HwResult::kClosed;
      }
      s.present = tx == Tx::kOk;
      s.dead = !s.present;
      if (s.present) note_error_bits(s, reply.code);
    }
  }
  for (const auto& s : servos_)
    if (!s.present) missing_.push_back(s.joint->name + " (id " + std::to_string(s.id) + ")");
  if (!missing_.empty()) {
    std::string list;
    for (const auto& m : missing_) list += (list.empty() ? "" : ", ") + m;
    last_error_ = "servos not answering: " + list;
    if (!options_.allow_partial) {
      last_error_ += "; torque stays off (allow_partial not set)";
      close_ports();
      return HwResult::kTimeout;
    }
  }
  if (const HwResult r = write_control_table(); r != HwResult::kOk) return r;
  started_ = true;
  cycle_open_ = false;
  last_read_start_ = -1.0;
  return HwResult::kOk;
}

HwResult DynamixelBackend::read(double now, hw::RobotState& out) {
  out = last_;
  out.stamp = now;
  if (!started_) {
    last_error_ = last_error_.empty() ? "not started" : last_error_;
    return HwResult::kClosed;
  }
  const double t0 = steady_seconds();
  close_cycle();
  if (last_read_start_ >= 0.0) {
    metrics_.period_last = t0 - last_read_start_;
    const double n = static_cast<double>(std::max<std::uint64_t>(1, metrics_.cycles));
    metrics_.period_mean += (metrics_.period_last - metrics_.period_mean) / n;
  }
  last_read_start_ = t0;
  cycle_open_ = true;
  cycle_bus_time_ = 0.0;
  cycle_tx0_ = bus_->bytes_written();
  cycle_rx0_ = bus_->bytes_read();

  HwResult worst = HwResult::kOk;
  if (!read_positions(out, worst)) {
    close_ports();
    return HwResult::kClosed;
  }
  read_round_robin(worst);
  if (worst == HwResult::kClosed) {
    close_ports();
    return HwResult::kClosed;
  }
  for (std::size_t k = 0; k < kJoints; ++k) {
    const Servo& s = servos_[k];
    const double max_torque = s.joint->max_torque;
    if (s.have_status) out.effort[k] = servo::load_to_fraction(*s.joint, s.load) * max_torque;
    if ((s.error & kFaultBits) != 0) worsen(worst, HwResult::kFault);
  }
  worsen(worst, read_imu(now, out));
  out.contact_known = false;  // no foot switches on this robot
  out.seq = last_.seq + 1;
  cycle_ += 1;
  cycle_bus_time_ += steady_seconds() - t0;
  last_ = out;
  // An IMU port that vanished leaves the servo bus open: stop() still brings the servos to their
  // safe pose and turns their torque off.
  return worst;
}

HwResult DynamixelBackend::write(const hw::JointTargets& targets) {
  if (!started_) {
    metrics_.rejected_writes += 1;
    return HwResult::kClosed;
  }
  const double t0 = steady_seconds();
  if (!targets.torque_enable) {
    // Explicit whenever any servo may hold torque, also torque found on at start.
    if (torque_on() && sync_write_byte(reg::kTorqueEnable, 0) == Tx::kClosed) {
      close_ports();
      return HwResult::kClosed;
    }
    set_torque(false);
    cycle_bus_time_ += steady_seconds() - t0;
    return HwResult::kOk;
  }
  // Last line before the bus: nothing that is not a finite angle goes out.
  for (std::size_t k = 0; k < kJoints; ++k) {
    if (!std::isfinite(targets.position[k])) {
      metrics_.rejected_writes += 1;
      last_error_ = "write refused: target of " + servos_[k].joint->name + " is not finite";
      return HwResult::kFault;
    }
  }
  std::array<std::uint16_t, kJoints> goal{};
  for (std::size_t k = 0; k < kJoints; ++k) {
    Servo& s = servos_[k];
    const double q = targets.position[k];
    const double clamped = std::clamp(q, s.joint->lower, s.joint->upper);
    if (clamped != q) s.limit_clamps += 1;
    const PositionUnits u = servo::q_to_units(*s.joint, clamped);
    if (u.status == ConvertStatus::kClamped) s.range_clamps += 1;
    goal[k] = u.units;
    s.goal = u.units;
  }
  const Tx sent = sync_write_words(reg::kGoalPosition, goal);
  if (sent == Tx::kClosed) {
    close_ports();
    return HwResult::kClosed;
  }
  // A SYNC_WRITE that did not leave within its timeout: the goals are not what the servos execute.
  write_failed_ = sent != Tx::kOk;
  if (write_failed_) {
    last_error_ = "goal SYNC_WRITE timed out: " + last_error_;
    return HwResult::kTimeout;
  }
  if (!all_torque_on()) {  // goal first, then torque: enabling never jumps to a stale goal
    const Tx on = sync_write_byte(reg::kTorqueEnable, 1);
    if (on == Tx::kClosed) {
      close_ports();
      return HwResult::kClosed;
    }
    write_failed_ = on != Tx::kOk;
    if (write_failed_) return HwResult::kTimeout;
    set_torque(true);
  }
  cycle_bus_time_ += steady_seconds() - t0;
  return HwResult::kOk;
}

void DynamixelBackend::stop() {
  if (!started_) return;
  close_cycle();
  if (torque_on() && safe_pose_) {
    const std::uint16_t speed = servo::dq_to_moving_speed(options_.stop_speed);
    std::array<std::uint16_t, kJoints> speeds{};
    speeds.fill(speed);
    hw::JointTargets t;
    t.position = *safe_pose_;
    if (sync_write_words(reg::kMovingSpeed, speeds) == Tx::kOk && write(t) == HwResult::kOk) {
      const auto deadline = std::chrono::steady_clock::now() +
                            std::chrono::duration<double>(options_.stop_timeout);
      hw::RobotState st;
      while (std::chrono::steady_clock::now() < deadline && started_) {
        bool arrived = true;
        HwResult worst = HwResult::kOk;
        if (!read_positions(st, worst)) break;
        for (const auto& s : servos_) {
          if (s.present && !s.dead && std::abs(int{s.position} - int{s.goal}) > 4) arrived = false;
        }
        if (arrived) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::array<std::uint16_t, kJoints> max_speed{};  // 0 = the servo's maximum again
      if (bus_) sync_write_words(reg::kMovingSpeed, max_speed);
    }
  }
  if (bus_) sync_write_byte(reg::kTorqueEnable, 0);
  close_ports();
}

}  // namespace hexapod::dynamixel
