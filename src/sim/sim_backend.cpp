#include "hexapod/sim/sim_backend.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/stability.hpp"
#include "hexapod/core/units.hpp"
#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/imu.hpp"
#include "hexapod/sim/render.hpp"
#include "hexapod/sim/servo.hpp"
#include "hexapod/sim/world.hpp"

namespace hexapod::sim {

using hw::HwResult;

namespace {


bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }
bool finite_non_negative(double x) { return std::isfinite(x) && x >= 0.0; }

void check(bool ok, const std::string& what) {
  if (!ok) throw SimError("SimOptions: " + what);
}

void check_options(const SimOptions& o) {
  check(finite_positive(o.physics_step) && o.physics_step <= 0.01, "physics_step must be in (0, 0.01] s");
  check(finite_positive(o.control_period), "control_period must be > 0 s");
  const double ratio = o.control_period / o.physics_step;
  check(std::abs(ratio - std::round(ratio)) < 1e-6 && ratio >= 1.0,
        "control_period must be a whole number of physics steps");
  check(std::isfinite(o.bus_latency), "bus_latency must be finite (< 0 means one control period)");
  check(finite_non_negative(o.imu_angle_noise) && finite_non_negative(o.gyro_noise) && finite_non_negative(o.accel_noise),
        "noise levels must be >= 0");
  check(finite_positive(o.overturn_tilt_deg) && o.overturn_tilt_deg < 180.0, "overturn_tilt_deg must be in (0, 180)");
  check(finite_positive(o.max_catch_up), "max_catch_up must be > 0 s");
  check(std::isfinite(o.slope_deg) && o.slope_deg >= 0.0 && o.slope_deg < 90.0, "slope_deg must be in [0, 90)");
  check(std::isfinite(o.slope_direction_deg), "slope_direction_deg must be finite");
  check(finite_positive(o.foot_friction), "foot_friction must be > 0");
  for (double b : o.imu_bias) check(std::isfinite(b) && std::abs(b) < 0.2, "imu_bias must be within 0.2 rad");
  try {
    servo::validate(o.servo_control);
  } catch (const servo::ConfigError& e) {
    check(false, e.what());
  }
}

Eigen::Matrix3d body_rotation(const mjData* d, int body) {
  // MuJoCo's xmat is row-major.
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}

}  // namespace

const char* to_string(OverturnCause c) {
  switch (c) {
    case OverturnCause::kNone: return "none";
    case OverturnCause::kTilt: return "tilt";
    case OverturnCause::kBodyContact: return "body contact";
  }
  return "?";
}

WorldSpec SimOptions::world() const {
  WorldSpec w;
  w.slope_deg = slope_deg;
  w.slope_direction_deg = slope_direction_deg;
  w.foot_friction = foot_friction;
  w.timestep = physics_step;
  w.noslip_iterations = noslip_iterations;
  w.truth = truth;
  return w;
}

struct SimBackend::Impl {
  Impl(const RobotModel& robot, const SimOptions& o, const std::string& mjcf)
      : world(mjcf, robot),
        servos(robot, o.servo_control, o.bus_latency < 0.0 ? o.control_period : o.bus_latency),
        imu(ImuNoise{o.imu_angle_noise, o.gyro_noise, o.accel_noise, o.imu_bias[0], o.imu_bias[1], o.imu_bias[2]}, o.seed),
        dt(o.physics_step),
        steps_per_period(static_cast<long>(std::llround(o.control_period / o.physics_step))),
        overturn_cos(std::cos(deg_to_rad(o.overturn_tilt_deg))) {
    world.fill_ground(o.truth);
    const WorldSpec w = o.world();
    normal = slope_normal(w);
    uphill = uphill_direction(w);
    const mjData* d = world.data();
    start = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * world.torso_body());
    heading0 = body_rotation(d, world.torso_body()).col(1);
    for (std::size_t k = 0; k < kJoints; ++k) q[k] = d->qpos[world.qpos_adr(k)];
    servos.reset(q);
  }

  // One physics step with the servo loop; false once faulted.
  bool step() {
    if (diverged) return false;
    mjModel* m = world.model();
    mjData* d = world.data();
    for (std::size_t k = 0; k < kJoints; ++k) {
      q[k] = d->qpos[world.qpos_adr(k)];
      dq[k] = d->qvel[world.dof_adr(k)];
    }
    servos.step(d->time, dt, q, dq, torque);
    for (std::size_t k = 0; k < kJoints; ++k) d->ctrl[world.actuator(k)] = torque[k];
    try {
      mj_step(m, d);
    } catch (const MujocoError& e) {
      fail(e.what());
      return false;
    }
    ++steps;
    if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQVEL].number > 0 ||
        d->warning[mjWARN_BADQPOS].number > 0) {
      fail("physics diverged (MuJoCo reset the state after a non-finite value)");
      return false;
    }
    if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0) {
      fail("MuJoCo contact or constraint buffer full: contacts were dropped");
      return false;
    }
    check_overturn();
    return true;
  }

  void fail(const std::string& why) {
    diverged = true;
    divergence = why;
  }

  double tilt_cos() const { return body_rotation(world.data(), world.torso_body()).col(2).dot(normal); }

  // Feet and torso against the ground, from MuJoCo's contact list.
  bool scan_contacts(std::array<bool, kLegs>& feet) const {
    const mjData* d = world.data();
    feet.fill(false);
    bool torso = false;
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
      const int other = g1 == world.ground_geom() ? g2 : (g2 == world.ground_geom() ? g1 : -1);
      if (other < 0) continue;
      if (other == world.torso_geom()) torso = true;
      for (std::size_t i = 0; i < kLegs; ++i)
        if (other == world.foot_geom(i)) feet[i] = true;
    }
    return torso;
  }

  void check_overturn() {
    if (overturned) return;
    std::array<bool, kLegs> feet{};
    const double c = tilt_cos();
    OverturnCause cause_now = OverturnCause::kNone;
    if (scan_contacts(feet))
      cause_now = OverturnCause::kBodyContact;
    else if (c < overturn_cos)
      cause_now = OverturnCause::kTilt;
    if (cause_now == OverturnCause::kNone) return;
    overturned = true;
    cause = cause_now;
    overturn_tilt_deg = std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg;
    overturn_time = world.data()->time;
  }

  bool faulted() const { return overturned || diverged; }

  SimWorld world;
  ServoBank servos;
  ImuModel imu;
  double dt;
  long steps_per_period;
  double overturn_cos;
  Eigen::Vector3d normal, uphill, start, heading0;
  std::array<double, kJoints> q{}, dq{}, torque{};
  double epoch = 0.0;
  bool epoch_set = false;
  std::uint64_t pending_periods = 0, seq = 0, steps = 0;
  bool overturned = false, diverged = false;
  OverturnCause cause = OverturnCause::kNone;
  double overturn_tilt_deg = 0.0, overturn_time = 0.0;
  std::string divergence, last_error;
  std::uint64_t rejected_commands = 0, dropped_commands = 0, catch_up_skips = 0;
};

SimBackend::SimBackend(const RobotModel& robot, const SimOptions& options) : robot_(robot), options_(options) {
  check_options(options_);
}

SimBackend::~SimBackend() = default;

HwResult SimBackend::start() {
  try {
    mjcf_ = generate_mjcf(robot_, options_.world());
    impl_ = std::make_unique<Impl>(robot_, options_, mjcf_);
  } catch (const SimError& e) {
    impl_.reset();
    start_error_ = e.what();
    return HwResult::kFault;
  }
  start_error_.clear();
  return HwResult::kOk;
}

HwResult SimBackend::advance(double period) {
  if (!impl_) return HwResult::kClosed;
  Impl& s = *impl_;
  if (options_.mode != StepMode::kLockstep) {
    s.last_error = "advance() is for lockstep mode; realtime mode follows read(now)";
    return HwResult::kFault;
  }
  if (!finite_non_negative(period)) {
    s.last_error = "advance(period): period must be finite and >= 0";
    return HwResult::kFault;
  }
  s.pending_periods = 0;
  const long n = std::lround(period / s.dt);
  for (long i = 0; i < n && s.step(); ++i) {
  }
  return s.faulted() ? HwResult::kFault : HwResult::kOk;
}

HwResult SimBackend::read(double now, hw::RobotState& out) {
  if (!impl_) return HwResult::kClosed;
  Impl& s = *impl_;
  mjData* d = s.world.data();
  if (options_.mode == StepMode::kLockstep) {
    const long n = static_cast<long>(s.pending_periods) * s.steps_per_period;
    s.pending_periods = 0;
    for (long i = 0; i < n && s.step(); ++i) {
    }
  } else if (std::isfinite(now)) {
    if (!s.epoch_set) {
      s.epoch = now - d->time;
      s.epoch_set = true;
    }
    if (now - s.epoch - d->time > options_.max_catch_up) {  // caller stalled: do not run minutes at once
      s.epoch = now - d->time - options_.max_catch_up;
      ++s.catch_up_skips;
    }
    while (d->time + 0.5 * s.dt <= now - s.epoch && s.step()) {
    }
  } else {
    s.last_error = "read(now): now is not finite";
  }

  out.stamp = options_.mode == StepMode::kLockstep ? d->time : s.epoch + d->time;
  out.seq = ++s.seq;
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = robot_.joint(k);
    out.position[k] = quantize_position(j, d->qpos[s.world.qpos_adr(k)]);
    out.velocity[k] = d->qvel[s.world.dof_adr(k)];
    out.effort[k] = d->actuator_force[s.world.actuator(k)];
  }
  s.scan_contacts(out.foot_contact);
  out.contact_known = true;
  const Eigen::Matrix3d R_p = body_rotation(d, s.world.torso_body());
  const Eigen::Map<const Eigen::Vector3d> gyro(d->sensordata + s.world.gyro_adr());
  const Eigen::Map<const Eigen::Vector3d> acc(d->sensordata + s.world.accel_adr());
  s.imu.sample(R_p, gyro, acc, out.imu);
  return s.faulted() ? HwResult::kFault : HwResult::kOk;
}

HwResult SimBackend::write(const hw::JointTargets& targets) {
  if (!impl_) return HwResult::kClosed;
  Impl& s = *impl_;
  for (std::size_t k = 0; k < kJoints; ++k) {
    if (!std::isfinite(targets.position[k])) {
      ++s.rejected_commands;
      s.last_error = "command rejected: goal of " + robot_.joint(k).name + " is not finite";
      return HwResult::kFault;  // as the Dynamixel backend: a refused goal, not a bus failure
    }
  }
  if (!s.servos.write(targets, s.world.data()->time)) ++s.dropped_commands;
  if (options_.mode == StepMode::kLockstep) ++s.pending_periods;
  return s.faulted() ? HwResult::kFault : HwResult::kOk;
}

void SimBackend::stop() { impl_.reset(); }

double SimBackend::sim_time() const { return impl_ ? impl_->world.data()->time : 0.0; }

const SimWorld* SimBackend::world() const { return impl_ ? &impl_->world : nullptr; }

void SimBackend::telemetry(SimTelemetry& out) const {
  out = SimTelemetry{};
  if (!impl_) return;
  const Impl& s = *impl_;
  const mjData* d = s.world.data();
  const int b = s.world.torso_body();
  const Eigen::Map<const Eigen::Vector3d> p(d->xpos + 3 * b);
  out.sim_time = d->time;
  for (int i = 0; i < 3; ++i) out.body_position[i] = p[i];
  for (int i = 0; i < 4; ++i) out.body_orientation[i] = d->xquat[4 * b + i];
  out.tilt_deg = std::acos(std::clamp(s.tilt_cos(), -1.0, 1.0)) * kRadToDeg;
  out.distance_m = (p - s.start).dot(s.heading0);
  out.uphill_m = (p - s.start).dot(s.uphill);
  s.scan_contacts(out.foot_contact);
  for (std::size_t i = 0; i < kLegs; ++i)
    for (int k = 0; k < 3; ++k) out.foot_position[i][k] = d->site_xpos[3 * s.world.foot_site(i) + k];
  const int root = s.world.model()->body_rootid[b];
  for (int k = 0; k < 3; ++k) out.com_position[k] = d->subtree_com[3 * root + k];
  std::array<Vec2, kLegs> feet;
  for (std::size_t i = 0; i < kLegs; ++i) feet[i] = Vec2(out.foot_position[i][0], out.foot_position[i][1]);
  SupportPolygon poly;
  support_polygon(feet, out.foot_contact, poly);
  out.true_margin_m = stability_margin(poly, Vec2(out.com_position[0], out.com_position[1]));
  out.overturned = s.overturned;
  out.cause = s.cause;
  out.steps = s.steps;
}

SimTelemetry SimBackend::telemetry() const {
  SimTelemetry t;
  telemetry(t);
  return t;
}

void SimBackend::render_png(const std::string& path, int width, int height) const {
  if (!impl_) throw SimError("render_png: the simulation is not started");
  CameraSpec camera;
  camera.lookat_body = impl_->world.torso_body();
  hexapod::sim::render_png(impl_->world, path, width, height, camera);
}

void SimBackend::diagnostics(std::vector<hw::DiagStatus>& out) const {
  hw::DiagStatus st;
  st.name = "sim";
  st.hardware_id = "mujoco " + std::string(mj_versionString());
  auto put = [&st](const char* key, const auto& value) {
    std::ostringstream os;
    os << value;
    st.values.emplace_back(key, os.str());
  };
  put("slope_deg", options_.slope_deg);
  put("slope_direction_deg", options_.slope_direction_deg);
  put("mode", options_.mode == StepMode::kLockstep ? "lockstep" : "realtime");
  if (!impl_) {
    st.level = start_error_.empty() ? hw::DiagLevel::kStale : hw::DiagLevel::kError;
    st.message = start_error_.empty() ? "not running" : start_error_;
    out.push_back(std::move(st));
    return;
  }
  const Impl& s = *impl_;
  const SimTelemetry t = telemetry();
  std::ostringstream msg;
  msg.precision(3);
  if (s.diverged) {
    st.level = hw::DiagLevel::kError;
    msg << s.divergence;
  } else if (s.overturned) {
    st.level = hw::DiagLevel::kError;
    msg << std::fixed << "overturned ("
        << (s.cause == OverturnCause::kBodyContact ? std::string("body touches the ground")
                                                   : "tilt past " + std::to_string(options_.overturn_tilt_deg).substr(0, 4) + " deg")
        << "): tilt " << s.overturn_tilt_deg << " deg from the slope normal at t = " << s.overturn_time << " s";
  } else if (!s.last_error.empty()) {
    st.level = hw::DiagLevel::kWarn;
    msg << s.last_error;
  } else {
    msg << "running";
  }
  st.message = msg.str();
  put("sim_time_s", t.sim_time);
  put("tilt_deg", t.tilt_deg);
  put("distance_m", t.distance_m);
  put("overturned", t.overturned ? "true" : "false");
  put("overturn_cause", to_string(s.cause));
  put("physics_steps", t.steps);
  put("clamped_goals", s.servos.clamped_goals());
  put("rejected_commands", s.rejected_commands);
  put("dropped_commands", s.dropped_commands);
  put("realtime_catch_up_skips", s.catch_up_skips);
  put("mujoco_warnings", mujoco_warning_count());
  out.push_back(std::move(st));
}

std::unique_ptr<SimBackend> make_sim_backend(const RobotModel& robot, const SimOptions& options) {
  return std::make_unique<SimBackend>(robot, options);
}

}  // namespace hexapod::sim
