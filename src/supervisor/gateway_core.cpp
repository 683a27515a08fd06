#include "hexapod/supervisor/gateway_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/supervisor/sensor_watch.hpp"

namespace hexapod::supervisor {

const char* to_string(CommandMode m) {
  switch (m) {
    case CommandMode::kWaiting: return "waiting";
    case CommandMode::kActive: return "active";
    case CommandMode::kHold: return "hold";
    case CommandMode::kSafe: return "safe";
  }
  return "unknown";
}

const char* to_string(HoldReason r) {
  switch (r) {
    case HoldReason::kNone: return "none";
    case HoldReason::kNoCommandYet: return "no joint command yet";
    case HoldReason::kCommandsSilent: return "joint commands silent";
    case HoldReason::kSafeState: return "safe state";
    case HoldReason::kHardwareFault: return "hardware fault";
    case HoldReason::kWriteFailed: return "goal write failed";
    case HoldReason::kSecondWriter: return "second joint-command writer";
    case HoldReason::kGaitRelaxed: return "gait relaxed";
    case HoldReason::kNewControl: return "new control service relaxed: holding until it stands";
    case HoldReason::kPlannedSit: return "planned sit";
  }
  return "unknown";
}

GatewayCore::GatewayCore(const RobotModel& model, hw::HardwareInterface& hw, GatewayPolicy policy)
    : model_(model), hw_(hw), p_(policy), safety_(model, policy.speed_fraction), sit_(model, policy.sit_speed, policy.sit_height) {
  standing_pose(model_, stand_);
}

hw::HwResult GatewayCore::start(hw::RobotState& state) {
  const hw::HwResult r = hw_.read(0.0, state);
  safety_.reset(state.position);
  goal_ = safety_.last();
  targets_.position = goal_;
  unknown_joints_ = static_cast<std::size_t>(
      std::count_if(state.position.begin(), state.position.end(), [](double q) { return !std::isfinite(q); }));
  if (unknown_joints_ > 0) p_.hold_at_start = false;  // no known place to hold
  // Torque found on (a gateway restarted under a standing robot): adopt it. Hold where the joints
  // are, torque on, as a restarted control is held: until a gait stands or a RELAX is commanded,
  // which then turns torque off explicitly.
  torque_adopted_ = hw_.torque_found_on() && unknown_joints_ == 0;
  if (torque_adopted_) {
    p_.hold_at_start = true;
    if (p_.follow_gait) gait_active_ = new_control_hold_ = true;
  }
  return r;
}

void GatewayCore::command(const JointVector& goal, double now) {
  goal_ = goal;
  last_command_ = now;
}

void GatewayCore::gait(bool active, bool new_writer, bool relax_commanded) {
  if (sitting_) {  // only a commanded RELAX ends a sit: the robot then stays down, torque off
    if (!(relax_commanded && !active)) return;
    sitting_ = seated_ = false;
    held_since_ = -1.0;
  }
  if (active) {
    gait_active_ = true;
    new_control_hold_ = torque_adopted_ = false;
    return;
  }
  // A restarted control: its RELAX is where it starts, not a request. Hold where the joints are
  // until it stands, or until a command it accepted leaves it relaxed (RELAX, STOP).
  if (new_writer && gait_active_ && targets_.torque_enable) new_control_hold_ = true;
  if (new_control_hold_ && !relax_commanded) return;
  new_control_hold_ = torque_adopted_ = false;
  gait_active_ = false;
}

void GatewayCore::second_writer(bool conflicted) { conflicted_ = conflicted; }

void GatewayCore::choose_targets(double now) {
  const double s = silence(now);
  if (last_command_ < 0.0) mode_ = CommandMode::kWaiting;  // no motion before the first command
  else if (s <= kMissedPeriods * p_.period) mode_ = CommandMode::kActive;
  else if (s > p_.safe_timeout) mode_ = CommandMode::kSafe;
  else mode_ = CommandMode::kHold;
  targets_.torque_enable = true;
  switch (mode_) {
    case CommandMode::kActive: targets_.position = goal_; reason_ = HoldReason::kNone; break;
    case CommandMode::kWaiting:  // the measured position (the safety filter started from it)
      targets_.position = safety_.last();
      targets_.torque_enable = p_.hold_at_start;
      reason_ = HoldReason::kNoCommandYet;
      break;
    case CommandMode::kHold: targets_.position = safety_.last(); reason_ = HoldReason::kCommandsSilent; break;
    case CommandMode::kSafe: {
      targets_.position = stand_;
      double err = 0.0;
      for (std::size_t k = 0; k < kJoints; ++k) err = std::max(err, std::abs(safety_.last()[k] - stand_[k]));
      targets_.torque_enable = !(p_.safe_relax && err < 1e-3);
      reason_ = HoldReason::kSafeState;
      break;
    }
  }
  if (faulted()) {  // fault policy: hold, whatever is commanded (relaxing would drop the chest)
    targets_.position = safety_.last();
    reason_ = fault_;
  }
  if (conflicted_) {  // two controllers: hold, follow neither
    targets_.position = safety_.last();
    reason_ = HoldReason::kSecondWriter;
  }
  if (new_control_hold_) {
    targets_.position = safety_.last();
    reason_ = HoldReason::kNewControl;
  }
  if (p_.follow_gait && !gait_active_) {  // RELAX: torque off, the goal tracks the joints
    targets_.position = safety_.last();
    targets_.torque_enable = false;
    if (mode_ != CommandMode::kWaiting) reason_ = HoldReason::kGaitRelaxed;
  }
  relaxed_ = !targets_.torque_enable && (mode_ == CommandMode::kWaiting || (p_.follow_gait && !gait_active_));
  bound_hold(now);
}

void GatewayCore::bound_hold(double now) {
  const bool holding = targets_.torque_enable && reason_ != HoldReason::kNone;
  if (!sitting_) {
    held_since_ = !holding ? -1.0 : held_since_ < 0.0 ? now : held_since_;
    if (held_since_ < 0.0 || now - held_since_ <= p_.hold_limit) return;
    if (!sit_.begin(safety_.last(), up_)) return;  // no feet below the chest: nothing to sit on
    sitting_ = true;
    seated_ = false;
    sit_start_ = now;
    sit_cause_ = reason_;
  }
  reason_ = HoldReason::kPlannedSit;
  relaxed_ = false;
  if (seated_) {  // down: torque off, the goal tracks the joints
    targets_.position = safety_.last();
    targets_.torque_enable = false;
    relaxed_ = true;
    return;
  }
  const double t = now - sit_start_;
  targets_.position = sit_.at(t);
  targets_.torque_enable = true;
  double err = 0.0;
  for (std::size_t k = 0; k < kJoints; ++k) err = std::max(err, std::abs(safety_.last()[k] - targets_.position[k]));
  seated_ = sit_.lowered(t) && err < 1e-3;
}

GatewayCore::Cycle GatewayCore::cycle(double now, double backend_time, hw::RobotState& state) {
  Cycle c;
  const CommandMode before = mode_;
  const bool sitting_before = sitting_, seated_before = seated_;
  choose_targets(now);
  c.mode_changed = mode_ != before;
  c.sit_changed = sitting_ != sitting_before || seated_ != seated_before || sitting_ != sit_seen_;
  sit_seen_ = sitting_;
  safety_.apply(targets_, p_.period);
  c.write = hw_.write(targets_);
  c.read = hw_.read(backend_time, state);
  if (state.imu.valid) {  // the vertical in {0}: R^T e_z, R of {0} in {G} (w, x, y, z)
    const auto& o = state.imu.orientation;
    const Eigen::Quaterniond R(o[0], o[1], o[2], o[3]);
    if (std::abs(R.norm() - 1.0) < 0.1) up_ = R.normalized().conjugate() * Vec3(0.0, 0.0, 1.0);
  }
  if (relaxed_) safety_.reset(state.position);  // torque off: the next goal starts from where the joints are
  // A goal write that did not go out (timed out, refused) is a fault as much as a servo's error
  // bits; a closed backend is the shell's to handle (it exits).
  const bool write_failed = c.write != hw::HwResult::kOk && c.write != hw::HwResult::kClosed;
  const HoldReason f = c.read == hw::HwResult::kFault ? HoldReason::kHardwareFault
                       : write_failed                 ? HoldReason::kWriteFailed
                                                      : HoldReason::kNone;
  c.fault_changed = (f == HoldReason::kNone) != (fault_ == HoldReason::kNone);
  fault_ = f;
  return c;
}

bool GatewayCore::step_to_stand(double backend_time, hw::RobotState& state) {
  targets_.position = stand_;
  targets_.torque_enable = true;
  safety_.apply(targets_, p_.period);
  hw_.write(targets_);
  hw_.read(backend_time, state);
  double err = 0.0;
  for (std::size_t j = 0; j < kJoints; ++j) err = std::max(err, std::abs(safety_.last()[j] - stand_[j]));
  return err < 1e-3;
}

void GaitStateWatch::see(GatewayCore& core, const Writer& writer, bool relaxed, std::uint32_t last_command_id,
                         bool accepted) {
  const bool new_writer = seen_ && writer != writer_;
  const bool verdict = last_command_id != 0 && (new_writer || last_command_id != last_command_);
  core.gait(!relaxed, new_writer, relaxed && verdict && accepted);
  writer_ = writer;
  seen_ = true;
  last_command_ = last_command_id;
}

GatewayHealth gateway_health(const GatewayCore& core, const std::string& fault_text, hw::HwResult last_read,
                             bool second_writer, const std::string& writers, const std::string& insecure_warning) {
  GatewayHealth g;
  g.level = core.mode() == CommandMode::kActive ? hw::DiagLevel::kOk : hw::DiagLevel::kWarn;
  g.message = std::string("joint commands: ") + to_string(core.mode());
  if (!insecure_warning.empty()) g.message += "; " + insecure_warning;
  if (core.new_control_hold()) {
    g.level = std::max(g.level, hw::DiagLevel::kWarn);
    const char* why = core.torque_adopted() ? "torque found on at start: holding where the joints are until the gait stands or RELAX is commanded"
                                            : to_string(HoldReason::kNewControl);
    g.message = std::string(why) + "; " + g.message;
  }
  if (core.faulted()) {  // ERROR means the gait must stop: the control service holds on it
    g.level = hw::DiagLevel::kError;
    g.fault = GatewayFault::kHardware;
    g.message = "hardware fault, holding the last safe goal: " + fault_text + "; " + g.message;
  } else if (last_read == hw::HwResult::kClosed) {
    g.level = hw::DiagLevel::kError;
    g.fault = GatewayFault::kBackendClosed;
    g.message += "; backend: closed";
  } else if (last_read != hw::HwResult::kOk) {  // a timeout or a corrupt reply: counted, not a reason to stop
    g.level = hw::DiagLevel::kWarn;
    g.message += std::string("; backend: ") + hw::to_string(last_read);
  }
  if (second_writer) {  // ERROR: the control services hold on it
    g.level = hw::DiagLevel::kError;
    g.fault = GatewayFault::kSecondWriter;
    g.message = "second joint-command writer, holding the last safe goal: " + writers + "; " + g.message;
  }
  if (core.sitting()) {  // ERROR until a RELAX ends it: the control service holds, STAND is refused
    g.level = hw::DiagLevel::kError;
    g.fault = GatewayFault::kPlannedSit;
    char text[160];
    std::snprintf(text, sizeof text, "planned sit (%s held past the hold limit): %s; command RELAX to acknowledge",
                  to_string(core.sit_cause()),
                  core.seated() ? "seated, torque off" : "lowering the body");
    g.message = std::string(text) + "; " + g.message;
  }
  return g;
}

}  // namespace hexapod::supervisor
