#include "hexapod/experiment/inproc.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <random>

#include "hexapod/core/units.hpp"
#include "hexapod/sim/sim_backend.hpp"
#include "hexapod/supervisor/control_supervisor.hpp"
#include "hexapod/supervisor/gateway_core.hpp"

namespace hexapod::experiment {
namespace {


Row make_row(const Stability& s, const hw::RobotState& st, const sim::SimTelemetry& t, std::uint32_t cycle, double period,
             std::int64_t k) {
  Row r;
  r.stamp_ns = k * static_cast<std::int64_t>(std::llround(period * 1e9));
  r.time_s = t.sim_time;
  r.has_stability = true;
  r.margin_m = s.margin;
  r.cog_proj_x = s.cog_projection.x();
  r.cog_proj_y = s.cog_projection.y();
  r.ideal_x = s.ideal_cog.x();
  r.ideal_y = s.ideal_cog.y();
  r.e_x = s.e.x();
  r.e_y = s.e.y();
  r.theta_c_x_deg = s.theta_c.x() * kRadToDeg;
  r.theta_c_y_deg = s.theta_c.y() * kRadToDeg;
  r.phase = static_cast<std::uint8_t>(s.phase);
  r.supporting_set = static_cast<std::uint8_t>(s.support);
  r.controller = static_cast<std::uint8_t>(s.controller);
  r.cycle = cycle;
  r.has_imu = st.imu.valid;
  r.imu_x_deg = st.imu.gamma * kRadToDeg;
  r.imu_y_deg = st.imu.beta * kRadToDeg;
  r.has_truth = true;
  r.sim_time = t.sim_time;
  r.tilt_deg = t.tilt_deg;
  r.distance_m = t.distance_m;
  r.uphill_m = t.uphill_m;
  r.contact = t.foot_contact;
  r.true_margin_m = t.true_margin_m;
  r.overturned = t.overturned;
  return r;
}

}  // namespace

GaitParams walk_of(const RobotModel& model, GaitKind gait, bool by_velocity, const BodyTwist& twist) {
  GaitParams w{model.gait.step_length, model.gait.step_height, model.gait.period};
  w.gait = gait;
  w.by_velocity = by_velocity;
  w.twist = twist;
  return w;
}

void write_footprints_csv(std::ostream& out, const RobotModel& model, const std::vector<FootSample>& feet) {
  out << "time_s,body_x,body_y,body_yaw_deg";
  for (const LegSpec& l : model.legs) out << ',' << l.name << "_x," << l.name << "_y," << l.name << "_z," << l.name << "_contact";
  out << '\n';
  char buf[64];
  for (const FootSample& f : feet) {
    std::snprintf(buf, sizeof buf, "%.4f,%.5f,%.5f,%.3f", f.time_s, f.body_x, f.body_y, f.body_yaw * kRadToDeg);
    out << buf;
    for (std::size_t i = 0; i < kLegs; ++i) {
      std::snprintf(buf, sizeof buf, ",%.5f,%.5f,%.5f,%d", f.position[i][0], f.position[i][1], f.position[i][2], f.contact[i] ? 1 : 0);
      out << buf;
    }
    out << '\n';
  }
}

double advance_of(const GaitParams& w) {
  return w.by_velocity ? std::hypot(w.twist.vx, w.twist.vy) * w.period : advance_per_cycle(w);
}

InprocResult run_inproc(const RobotModel& model, const GainSchedule* fuzzy, const InprocSpec& spec,
                        const std::atomic<bool>& cancel) {
  InprocResult res;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    sim::SimOptions so;
    so.slope_deg = spec.slope_deg;
    so.slope_direction_deg = spec.direction_deg;
    so.control_period = spec.period_s;
    so.bus_latency = spec.bus_latency_s;
    so.servo_control = spec.servo_control;
    so.mode = sim::StepMode::kLockstep;
    so.seed = spec.seed;
    sim::apply_world(spec.world, so);
    sim::SimBackend sim(model, so);
    if (sim.start() != hw::HwResult::kOk) {
      std::vector<hw::DiagStatus> d;
      sim.diagnostics(d);
      res.error = "simulator did not start" + (d.empty() ? std::string() : ": " + d.front().message);
      return res;
    }
    // The robot's own policy on both sides, in the gateway's lockstep order: the gateway's cycle
    // (watchdog, safety filter, fault latch) with hexapod_gateway's defaults for the sim backend,
    // and the control's supervisor (leases, sensor watchdog, fault priority) around the core.
    supervisor::GatewayPolicy gp;
    gp.period = spec.period_s;
    gp.hold_at_start = true;   // at_start "hold": the default off real hardware
    gp.follow_gait = false;
    gp.hold_limit = model.safety.hold_limit;
    gp.sit_speed = model.safety.sit_speed;
    gp.sit_height = model.safety.sit_height;
    supervisor::GatewayCore gateway(model, sim, gp);
    supervisor::ControlSupervisor control(model, spec.controller, fuzzy, spec.posture, {spec.period_s, true, 2.0});
    control.set_guard_always(spec.guard_only);
    hw::RobotState state;
    gateway.start(state);
    // The robot stands for a seeded time before WALK: the gait's phase against the IMU noise
    // and the settling of the stance differ from seed to seed, as discovery makes them differ
    // between DDS runs.
    std::mt19937_64 rng(spec.seed * 0x9E3779B97F4A7C15ull + 17);
    const double delay = spec.max_start_delay_s > 0.0
                             ? std::uniform_real_distribution<double>(0.0, spec.max_start_delay_s)(rng) : 0.0;
    const long walk_at = std::lround(delay / spec.period_s);
    auto request = [&](GaitCommandType type, const GaitParams& params, double now_s) {
      supervisor::GaitRequest r;
      r.type = type;
      r.params = params;
      r.controller = spec.controller;
      r.lease = spec.duration_s + 60.0;  // the run's own end stops it (no sender to renew it here)
      Refusal kind = Refusal::kNone;
      return control.command(now_s, static_cast<std::uint32_t>(type) + 1, r, "", kind);
    };
    request(GaitCommandType::kStand, {}, 0.0);
    const GaitParams walk = walk_of(model, spec.gait, spec.by_velocity, spec.twist);
    const long periods = std::lround(spec.duration_s / spec.period_s);
    const auto period_ns = static_cast<std::int64_t>(std::llround(spec.period_s * 1e9));
    double overturn_at = -1.0;
    JointVector goal{};
    Stability s;
    sim::SimTelemetry tel;
    res.rows.reserve(static_cast<std::size_t>(periods) + 1);
    for (long k = 0; k <= periods && !cancel.load(std::memory_order_relaxed); ++k) {
      const double t = spec.period_s * static_cast<double>(k);  // the robot's clock: both services' "now"
      if (k == walk_at) {
        const std::string why = request(GaitCommandType::kWalk, walk, t);
        if (!why.empty()) {
          res.error = "WALK refused: " + why;
          return res;
        }
      }
      if (state.imu.valid) control.imu(t, t, state.imu.gamma, state.imu.beta);
      control.joint_state(t, k * period_ns, state.position, goal, s);
      sim.telemetry(tel);
      if (spec.footprints) {
        const auto& q = tel.body_orientation;  // w x y z; yaw of the body's heading Y0 in the world
        const double yaw = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
        res.feet.push_back({tel.sim_time, tel.body_position[0], tel.body_position[1], yaw, tel.foot_position, tel.foot_contact});
      }
      res.rows.push_back(make_row(s, state, tel, control.core().gait().cycles(), spec.period_s, k));
      if (tel.overturned && overturn_at < 0.0) overturn_at = tel.sim_time;
      if (overturn_at >= 0.0 && tel.sim_time >= overturn_at + spec.after_overturn_s) break;
      // The task decided: done, or failed on a hold (the gait stays held until a new command).
      if (spec.task_m > 0.0 && k > walk_at && (tel.distance_m >= spec.task_m || s.phase == GaitPhase::kHold)) break;
      gateway.command(goal, t);
      gateway.cycle(t + spec.period_s, t + spec.period_s, state);  // lockstep: one period of physics per write
    }
    if (cancel.load()) {
      res.error = "cancelled";
      return res;
    }
    res.summary = summarize(res.rows, spec.slope_deg, spec.controller_label, control.core().gait().cycles(),
                            tel.overturned ? sim::to_string(tel.cause) : "", spec.task_m);
    res.summary.direction_deg = spec.direction_deg;
    res.summary.posture_law = to_string(control.core().posture().law());
    res.summary.seed = spec.seed;
    res.ok = true;
  } catch (const std::exception& e) {
    res.error = e.what();
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace hexapod::experiment
