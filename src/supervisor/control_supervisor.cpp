#include "hexapod/supervisor/control_supervisor.hpp"

#include <spdlog/spdlog.h>

namespace hexapod::supervisor {

ControlSupervisor::ControlSupervisor(const RobotModel& model, ControllerMode controller, const GainSchedule* fuzzy,
                                     PostureOptions posture, SupervisorOptions options)
    : model_(model), core_(model, controller, fuzzy, posture), o_(options),
      sensors_(options.period, options.lockstep, options.lockstep_timeout) {}

void ControlSupervisor::imu(double now, double stamp, double gamma, double beta) {
  gamma_ = gamma;
  beta_ = beta;
  sensors_.imu(now, stamp);
}

ControlSupervisor::Answer ControlSupervisor::joint_state(double now, std::int64_t stamp_ns, const JointVector& q,
                                                         JointVector& goal, Stability& s) {
  sensors_.joint_state(now, 1e-9 * static_cast<double>(stamp_ns));
  if (stamp_ns == last_stamp_ns_) {
    ++repeated_;
    return Answer::kRepeated;
  }
  double dt = last_stamp_ns_ < 0 ? o_.period : 1e-9 * static_cast<double>(stamp_ns - last_stamp_ns_);
  if (!(dt > 0.0) || dt > 10.0 * o_.period) dt = o_.period;  // clock jump or restart of the gateway
  last_stamp_ns_ = stamp_ns;
  if (sensors_.stale_imu(now)) watch_sensors(now);
  robot_time_ += dt;
  if (lease_end_ >= 0.0 && now >= lease_end_) {  // an expired WALK: STOP at the next safe phase
    lease_end_ = -1.0;
    walk_id_ = 0;
    ++leases_expired_;
    core_.command(GaitCommandType::kStop, core_.gait().params());
    spdlog::info("control: walk lease ran out: stopping at the next safe phase");
  }
  core_.tick(q, gamma_, beta_, dt, goal, s, sensors_.have_imu());  // no attitude yet: stance held
  ++ticks_;
  return Answer::kTicked;
}

std::string ControlSupervisor::apply(double now, const GaitRequest& req, Refusal& kind) {
  kind = admission(req.type, hw_fault_ || writers_fault_, sensor_fault_);
  if (kind == Refusal::kHardwareFault) return "hardware fault: " + (hw_fault_ ? hw_fault_reason_ : writers_reason_);
  if (kind == Refusal::kSensorMissing) return std::string("sensor data missing: ") + to_string(sensor_fault_);
  const ControllerMode previous = core_.posture().mode();
  core_.set_controller(req.controller);
  const CommandResult r = core_.command(req.type, req.params);
  if (!r.accepted) {
    core_.set_controller(previous);
    kind = r.refusal;
    return r.why();
  }
  lease_end_ = req.type == GaitCommandType::kWalk ? now + req.lease : -1.0;
  walk_id_ = 0;
  cmd_vel_lease_ = false;  // cmd_vel() sets it again for its own
  return {};
}

std::string ControlSupervisor::renew(double now, std::uint32_t id, double lease, Refusal& kind) {
  kind = Refusal::kLease;
  if (id == 0 || id != walk_id_ || lease_end_ < 0.0)
    return "renew " + std::to_string(id) + ": no walk with this id is running (it ended, or it never began here): "
           "send a new walk";
  if (!core_.gait().walking())
    return std::string("renew: the walk is not moving (phase ") + to_string(core_.gait().phase()) + "): send a new walk";
  kind = Refusal::kNone;
  lease_end_ = now + lease;
  ++renewals_;
  return {};
}

std::string ControlSupervisor::command(double now, std::uint32_t id, const GaitRequest& req,
                                       const std::string& decode_error, Refusal& kind) {
  std::string why = decode_error;
  if (why.empty() && req.renew) {
    // Not a verdict of its own: GaitState keeps one last command, and a stale sender's renewals
    // must not hide another sender's verdict. Told only when the walk it renews was the last
    // command and has ended (its sender then stops); an accepted one changes nothing visible.
    why = renew(now, id, req.lease, kind);
    if (why.empty() || id != last_command_id_) return why;
  } else if (why.empty()) {
    why = apply(now, req, kind);
    if (why.empty() && req.type == GaitCommandType::kWalk) walk_id_ = id;
  }
  last_command_id_ = id;
  last_accepted_ = why.empty();
  last_reason_ = why;
  verdict_pending_ = true;
  return why;
}

std::string ControlSupervisor::cmd_vel(double now, double vx, double vy, double yaw_rate, bool finite, Refusal& kind,
                                       bool* lease_started) {
  kind = Refusal::kNone;
  if (lease_started != nullptr) *lease_started = false;
  if (!finite) return "cmd_vel: a component is not finite";  // the gait checks the three it walks by
  GaitRequest req;
  req.type = vx == 0.0 && vy == 0.0 && yaw_rate == 0.0 ? GaitCommandType::kStop : GaitCommandType::kWalk;
  req.params = {model_.gait.step_length, model_.gait.step_height, model_.gait.period};
  req.params.by_velocity = true;
  req.params.twist = {vx, vy, yaw_rate};
  req.params.gait = core_.gait().kind();  // the gait of the last walk (tripod at first)
  req.controller = core_.posture().mode();
  req.lease = kCmdVelTimeout;
  const bool running = cmd_vel_lease_ && lease_end_ >= 0.0;  // an expired lease sets lease_end_ < 0
  std::string why = apply(now, req, kind);
  if (why.empty() && req.type == GaitCommandType::kWalk) {
    cmd_vel_lease_ = true;
    if (lease_started != nullptr) *lease_started = !running;
  }
  return why;
}

bool ControlSupervisor::gateway_status(bool error, const std::string& message) {
  const std::string reason = "gateway: " + message;
  if (error && (!hw_fault_ || hw_fault_reason_ != reason)) {
    hw_fault_reason_ = reason;
    hw_fault_ = true;
    core_.sensor_fault(hw_fault_reason_.c_str());
    spdlog::warn("control: {}: holding the stance", hw_fault_reason_);
    fault_changed_ = true;
    return true;
  }
  if (!error && hw_fault_) {
    hw_fault_ = false;
    spdlog::info("control: hardware fault cleared ({}); walking resumes on a new command", hw_fault_reason_);
    fault_changed_ = true;
    return true;
  }
  return false;
}

bool ControlSupervisor::watch_sensors(double now) {
  const SensorFault f = sensors_.check(now);
  if (f != SensorFault::kNone && sensor_fault_ == SensorFault::kNone) {
    spdlog::warn("control: {}: holding the stance", to_string(f));
    sensor_fault_ = f;
    core_.sensor_fault(to_string(f));
  } else if (f == SensorFault::kNone && sensor_fault_ != SensorFault::kNone) {
    spdlog::info("control: sensor data back ({} cleared); walking resumes on a new command", to_string(sensor_fault_));
    sensor_fault_ = SensorFault::kNone;
  } else {
    return false;
  }
  fault_changed_ = true;
  return true;
}

bool ControlSupervisor::sensor_writer(SensorStream stream, const SensorWriters::Key& writer, double now) {
  return (stream == SensorStream::kJointStates ? js_writers_ : imu_writers_).sample(writer, now);
}

void ControlSupervisor::name_writer(SensorStream stream, const SensorWriters::Key& writer, std::string description) {
  (stream == SensorStream::kJointStates ? js_writers_ : imu_writers_).name(writer, std::move(description));
}

bool ControlSupervisor::watch_writers(double now) {
  js_writers_.update(now);
  imu_writers_.update(now);
  const bool conflicted = js_writers_.conflicted() || imu_writers_.conflicted();
  if (conflicted == writers_fault_) return false;
  writers_fault_ = conflicted;
  fault_changed_ = true;
  if (conflicted) {
    std::string names;
    for (const SensorWriters* w : {&js_writers_, &imu_writers_})
      if (w->conflicted()) names += (names.empty() ? "" : "; ") + w->describe(now);
    writers_reason_ = "a second gateway on this namespace: " + names;
    core_.sensor_fault(writers_reason_.c_str());
    spdlog::error("control: {}: holding the stance (stop the other gateway or give it its own --namespace)",
                  writers_reason_);
  } else {
    spdlog::info("control: one gateway again (was {}); walking resumes on a new command", writers_reason_);
  }
  return true;
}

bool ControlSupervisor::verdict_due(double now) {
  if (!verdict_pending_ || now - last_verdict_ < o_.period) return false;
  last_verdict_ = now;
  return true;
}

const char* ControlSupervisor::fault_reason() const {
  if (hw_fault_) return hw_fault_reason_.c_str();
  if (writers_fault_) return writers_reason_.c_str();
  if (sensor_fault_ != SensorFault::kNone) return to_string(sensor_fault_);
  return core_.gait().fault_reason();
}

GaitReport ControlSupervisor::report() {
  verdict_pending_ = false;
  fault_changed_ = false;
  last_phase_ = core_.gait().phase();
  GaitReport r;
  r.phase = last_phase_;
  r.cycles = core_.gait().cycles();
  r.gait = core_.gait().kind();
  r.controller = core_.posture().mode();
  r.last_command_id = last_command_id_;
  r.last_accepted = last_accepted_;
  r.reason = last_reason_;
  r.fault = fault_reason();
  return r;
}

}  // namespace hexapod::supervisor
