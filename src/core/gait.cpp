#include "hexapod/core/gait.hpp"

#include <cmath>
#include <cstdio>

namespace hexapod {
namespace {

CommandResult accept() {
  CommandResult r;
  r.accepted = true;
  std::snprintf(r.reason.data(), r.reason.size(), "accepted");
  return r;
}

template <typename... Args>
CommandResult reject(Refusal kind, const char* fmt, Args... args) {
  CommandResult r;
  r.refusal = kind;
  std::snprintf(r.reason.data(), r.reason.size(), fmt, args...);
  return r;
}

}  // namespace

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::kNone: return "none";
    case Refusal::kUnknownCommand: return "unknown command";
    case Refusal::kUnknownController: return "unknown controller";
    case Refusal::kUnknownGait: return "unknown gait";
    case Refusal::kLease: return "lease_duration";
    case Refusal::kNotFinite: return "walk parameters must be finite";
    case Refusal::kPeriod: return "period";
    case Refusal::kStepLength: return "step_length";
    case Refusal::kStepHeight: return "step_height";
    case Refusal::kWorkspace: return "step leaves the workspace";
    case Refusal::kRelaxed: return "robot is relaxed";
    case Refusal::kWhileWalking: return "cannot stand while walking";
    case Refusal::kHardwareFault: return "hardware fault";
    case Refusal::kSensorMissing: return "sensor data missing";
  }
  return "unknown";
}

namespace {

double swing_lift(double tau, double height) { return height * std::sin(M_PI * tau); }

}  // namespace

double strokes_per_period(GaitKind g) { return g == GaitKind::kTripod ? 1.5 : 1.0 / (1.0 - swing_fraction(g)); }

Stroke stroke_of(const GaitParams& p) {
  if (!p.by_velocity) return {0.0, p.step_length, 0.0};
  const double k = p.period / strokes_per_period(p.gait);  // s per stroke: the mean over a period is the twist
  return {-p.twist.vy * k, p.twist.vx * k, p.twist.yaw_rate * k};  // base_link (x fwd, y left) -> {0}
}

Vec3 foot_on_stroke(const Stroke& xi, const Vec3& p_n, double u) {
  const double th = u * xi.dpsi, c = std::cos(th), s = std::sin(th);
  // exp of the twist u xi in SE(2): rotation th, translation V(th) (u dx, u dy).
  const double a = std::abs(th) < 1e-9 ? 1.0 - th * th / 6.0 : s / th;
  const double b = std::abs(th) < 1e-9 ? th / 2.0 : (1.0 - c) / th;
  const double tx = u * (a * xi.dx - b * xi.dy), ty = u * (b * xi.dx + a * xi.dy);
  return {c * p_n.x() - s * p_n.y() + tx, s * p_n.x() + c * p_n.y() + ty, p_n.z()};
}

const char* to_string(GaitPhase p) {
  switch (p) {
    case GaitPhase::kRelaxed: return "relaxed";
    case GaitPhase::kStand: return "step1-stand";
    case GaitPhase::kStep2: return "step2";
    case GaitPhase::kStep3: return "step3";
    case GaitPhase::kStep4: return "step4";
    case GaitPhase::kHold: return "hold";
    case GaitPhase::kStepIn: return "stepping-in";
    case GaitPhase::kWalk: return "walking";
    case GaitPhase::kStepOut: return "stepping-out";
  }
  return "unknown";
}

const char* to_string(GaitCommandType c) {
  switch (c) {
    case GaitCommandType::kStand: return "stand";
    case GaitCommandType::kWalk: return "walk";
    case GaitCommandType::kStop: return "stop";
    case GaitCommandType::kRelax: return "relax";
  }
  return "unknown";
}

Gait::Gait(const RobotModel& model)
    : model_(model), ripple_(model, GaitKind::kRipple), wave_(model, GaitKind::kWave) {
  params_.step_length = model.gait.step_length;
  params_.step_height = model.gait.step_height;
  params_.period = model.gait.period;
  stroke_ = stroke_of(params_);
}

CommandResult Gait::command(GaitCommandType type, const GaitParams& p, bool guard_enabled) {
  switch (type) {
    case GaitCommandType::kRelax:
      has_pending_ = switching_ = false;
      ripple_.reset();
      wave_.reset();
      enter(GaitPhase::kRelaxed);
      fault_reason_ = nullptr;
      return accept();
    case GaitCommandType::kStand:
      if (phase_ != GaitPhase::kRelaxed && phase_ != GaitPhase::kStand && phase_ != GaitPhase::kHold)
        return reject(Refusal::kWhileWalking, "cannot stand while walking (phase %s): send stop first", to_string(phase_));
      has_pending_ = switching_ = false;
      ripple_.reset();
      wave_.reset();
      enter(GaitPhase::kStand);
      fault_reason_ = nullptr;
      return accept();
    case GaitCommandType::kStop:
      switching_ = false;
      if (walking()) {
        if (periodic()) moving().request_stop();
        else stop_requested_ = true;
      }
      return accept();
    case GaitCommandType::kWalk: break;
    default: return reject(Refusal::kUnknownCommand, "unknown gait command %d", static_cast<int>(type));
  }
  if (!std::isfinite(p.step_length) || !std::isfinite(p.step_height) || !std::isfinite(p.period) ||
      !std::isfinite(p.twist.vx) || !std::isfinite(p.twist.vy) || !std::isfinite(p.twist.yaw_rate))
    return reject(Refusal::kNotFinite, "walk parameters must be finite (step_length %g m, step_height %g m, period %g s, "
                  "velocity %g m/s, %g m/s, %g rad/s)", p.step_length, p.step_height, p.period, p.twist.vx, p.twist.vy, p.twist.yaw_rate);
  if (p.period < kMinPeriod || p.period > kMaxPeriod)
    return reject(Refusal::kPeriod, "period %g s outside [%g, %g] s", p.period, kMinPeriod, kMaxPeriod);
  if (!p.by_velocity && p.step_length < 0.0) return reject(Refusal::kStepLength, "step_length %g m is negative", p.step_length);
  if (p.step_height < 0.0 || p.step_height > kMaxStepHeight)
    return reject(Refusal::kStepHeight, "step_height %g m outside [0, %g] m", p.step_height, kMaxStepHeight);
  if (p.gait != GaitKind::kTripod && p.gait != GaitKind::kRipple && p.gait != GaitKind::kWave)
    return reject(Refusal::kUnknownGait, "unknown gait %d (tripod 0, ripple 1, wave 2)", static_cast<int>(p.gait));
  if (phase_ == GaitPhase::kRelaxed) return reject(Refusal::kRelaxed, "robot is relaxed: send stand first");
  const Stroke xi = stroke_of(p);
  // How far along the stroke a foot goes: 1/2 each way, more in ripple and wave with a hand-over.
  const double sigma = swing_fraction(p.gait);
  const double r = p.gait == GaitKind::kTripod ? 0.5
                 : 0.5 * (1.0 - sigma + std::min(model_.gait.handover, 0.25 * sigma * p.period) / p.period) / (1.0 - sigma);
  for (std::size_t i = 0; i < kLegs; ++i) {
    for (double u : {-2 * r, -r, r, 2 * r}) {  // the ends, and between them for a turning stroke's arc
      u *= 0.5;
      for (double lift : {0.0, p.step_height}) {
        LegAngles q{};
        const Vec3 target = foot_on_stroke(xi, neutral_foot(model_, i), u) + Vec3(0.0, 0.0, lift);
        const IkStatus st = leg_inverse(model_.legs[i], target, q);
        if (st != IkStatus::kOk)
          return reject(Refusal::kWorkspace, "step leaves the workspace of leg %s (%s at u = %+.2f of a stroke of "
                        "(%+.3f m, %+.3f m, %+.3f rad) in {0}, lift %.3f m)", model_.legs[i].name.c_str(), to_string(st),
                        u, xi.dx, xi.dy, xi.dpsi, lift);
      }
    }
    // Ripple and wave swing along the chord: its middle, at full height.
    const Vec3 n = neutral_foot(model_, i);
    const Vec3 mid = 0.5 * (foot_on_stroke(xi, n, -r) + foot_on_stroke(xi, n, r)) + Vec3(0.0, 0.0, p.step_height);
    LegAngles q{};
    if (p.gait != GaitKind::kTripod && leg_inverse(model_.legs[i], mid, q) != IkStatus::kOk)
      return reject(Refusal::kWorkspace, "step leaves the workspace of leg %s (mid-swing of a stroke of (%+.3f m, %+.3f m, "
                    "%+.3f rad) in {0}, lift %.3f m)", model_.legs[i].name.c_str(), xi.dx, xi.dy, xi.dpsi, p.step_height);
  }
  guard_enabled_ = guard_enabled;
  stop_requested_ = false;
  fault_reason_ = nullptr;
  if (phase_ == GaitPhase::kStand || phase_ == GaitPhase::kHold) {
    params_ = p;
    has_pending_ = switching_ = false;
    start_walk();
  } else if (p.gait != params_.gait) {  // another gait: through step 1, the state they share
    switch_to_ = p;
    switching_ = true;
    has_pending_ = false;
    if (periodic()) moving().request_stop();
    else stop_requested_ = true;
  } else if (periodic() && phase_ == GaitPhase::kStepOut) {  // stepping out: walk again once stood
    switch_to_ = p;
    switching_ = true;
  } else if (periodic()) {  // from the next cycle start
    params_ = p;
    switching_ = false;
    moving().cancel_stop();
    moving().change(p.period, xi);
  } else {  // walking: the new stroke from the next step 2, where every foot is at u = 0
    pending_ = p;
    has_pending_ = true;
    switching_ = false;
  }
  return accept();
}

void Gait::start_walk() {
  cycles_ = 0;
  stop_requested_ = false;
  if (periodic()) {
    moving().start(params_.period, params_.step_height, stroke_of(params_));
    phase_ = GaitPhase::kStepIn;
    t_ = 0.0;
  } else {
    stroke_ = stroke_of(params_);
    enter(GaitPhase::kStep2);
  }
}

bool Gait::walking() const {
  switch (phase_) {
    case GaitPhase::kStep2: case GaitPhase::kStep3: case GaitPhase::kStep4:
    case GaitPhase::kStepIn: case GaitPhase::kWalk: case GaitPhase::kStepOut: return true;
    default: return false;
  }
}

bool Gait::controller_active() const {
  return phase_ == GaitPhase::kStep2 || phase_ == GaitPhase::kStep4 || phase_ == GaitPhase::kStepIn ||
         phase_ == GaitPhase::kWalk || phase_ == GaitPhase::kStepOut;
}

std::uint32_t Gait::cycles() const { return cycles_; }

void Gait::fault(const char* reason) {
  fault_reason_ = reason;
  switching_ = false;
  if (periodic()) moving().hold();
  if (phase_ != GaitPhase::kRelaxed) enter(GaitPhase::kHold);
}

double Gait::duration(GaitPhase p) const {
  switch (p) {
    case GaitPhase::kStep2: return 0.25 * params_.period;
    case GaitPhase::kStep3: return 0.5 * params_.period;
    case GaitPhase::kStep4: return 0.25 * params_.period;
    default: return 0.0;
  }
}

void Gait::enter(GaitPhase p) {
  if (p == GaitPhase::kStep2 && has_pending_) {
    params_ = pending_;
    stroke_ = stroke_of(params_);
    has_pending_ = false;
  }
  phase_ = p;
  t_ = 0.0;
  guard_t_ = 0.0;
  guard_waiting_ = (p == GaitPhase::kStep2) && guard_enabled_;
}

SupportSet Gait::support() const {
  switch (phase_) {
    case GaitPhase::kStepIn: case GaitPhase::kWalk: case GaitPhase::kStepOut: return SupportSet::kByLeg;
    case GaitPhase::kStep2: return guard_waiting_ ? SupportSet::kAll : SupportSet::kSetB;
    case GaitPhase::kStep3: return SupportSet::kSetA;
    case GaitPhase::kStep4: return SupportSet::kSetB;
    case GaitPhase::kRelaxed: return SupportSet::kNone;
    default: return SupportSet::kAll;
  }
}

std::array<bool, kLegs> Gait::supporting_legs() const {
  std::array<bool, kLegs> m{};
  const SupportSet s = support();
  if (s == SupportSet::kByLeg) {
    for (std::size_t i = 0; i < kLegs; ++i) m[i] = moving().supporting(i);
    return m;
  }
  for (std::size_t i = 0; i < kLegs; ++i) {
    const bool a = model_.in_set_a(i);
    m[i] = s == SupportSet::kAll || (s == SupportSet::kSetA && a) || (s == SupportSet::kSetB && !a);
  }
  return m;
}

void Gait::foot(std::size_t leg, double u, double lift, FootTargets& feet) const {
  feet[leg] = foot_on_stroke(stroke_, neutral_foot(model_, leg), u) + Vec3(0.0, 0.0, lift);
}

void Gait::update_periodic(double dt, FootTargets& feet) {
  PeriodicGait& g = moving();
  if (g.update(dt, feet)) {
    phase_ = GaitPhase::kStand;
    s_.fill(0.0);
  } else {
    phase_ = g.state() == PeriodicGait::State::kStepIn ? GaitPhase::kStepIn
           : g.state() == PeriodicGait::State::kWalk  ? GaitPhase::kWalk : GaitPhase::kStepOut;
  }
  cycles_ = g.cycles();
}

void Gait::update(double dt, double cog_error, FootTargets& feet) {
  if (phase_ == GaitPhase::kStepIn || phase_ == GaitPhase::kWalk || phase_ == GaitPhase::kStepOut ||
      (phase_ == GaitPhase::kHold && periodic())) {
    if (phase_ == GaitPhase::kHold) moving().update(0.0, feet);  // idle: where the feet were put down
    else update_periodic(dt, feet);
    if (phase_ == GaitPhase::kStand && switching_) {
      switching_ = false;
      params_ = switch_to_;
      start_walk();
    }
    return;
  }
  const double L = 1.0, h = params_.step_height;  // s below is a fraction of the stroke
  if (phase_ == GaitPhase::kStep2 && guard_waiting_) {
    if (stop_requested_) {
      stop_requested_ = false;
      enter(GaitPhase::kStand);
    } else if (cog_error <= model_.gait.epsilon) {
      guard_waiting_ = false;
    } else if ((guard_t_ += dt) > model_.gait.guard_timeout) {
      fault("COG did not reach the ideal COG within the step 2 guard timeout");
    }
  } else if (phase_ == GaitPhase::kStep2 && stop_requested_ && t_ == 0.0) {
    stop_requested_ = false;
    enter(GaitPhase::kStand);
  } else if (phase_ == GaitPhase::kStep2 || phase_ == GaitPhase::kStep3 || phase_ == GaitPhase::kStep4) {
    t_ += dt;
    if (t_ >= duration(phase_)) {
      const GaitPhase next = phase_ == GaitPhase::kStep2 ? GaitPhase::kStep3
                           : phase_ == GaitPhase::kStep3 ? GaitPhase::kStep4 : GaitPhase::kStep2;
      if (next == GaitPhase::kStep2) ++cycles_;
      enter(next);
      if (next == GaitPhase::kStep2 && stop_requested_) {
        stop_requested_ = false;
        enter(GaitPhase::kStand);
      }
    }
  }
  const double tau = duration(phase_) > 0.0 ? std::min(t_ / duration(phase_), 1.0) : 0.0;
  for (std::size_t i = 0; i < kLegs; ++i) {
    const bool a = model_.in_set_a(i);
    double s = 0.0, lift = 0.0;
    switch (phase_) {
      case GaitPhase::kStep2:
        if (a && !guard_waiting_) { s = 0.5 * L * tau; lift = swing_lift(tau, h); }
        break;
      case GaitPhase::kStep3:
        if (a) s = 0.5 * L - L * tau;
        else { s = 0.5 * L * tau; lift = swing_lift(tau, h); }
        break;
      case GaitPhase::kStep4:
        if (a) { s = -0.5 * L + 0.5 * L * tau; lift = swing_lift(tau, h); }
        else s = 0.5 * L - 0.5 * L * tau;
        break;
      case GaitPhase::kHold:  // put the feet down where they are
        s = s_[i];
        break;
      default: break;
    }
    s_[i] = s;
    foot(i, s, lift, feet);
  }
  if (phase_ == GaitPhase::kStand && switching_) {  // the tripod stopped: the next gait steps in
    switching_ = false;
    params_ = switch_to_;
    start_walk();
  }
}

}  // namespace hexapod
