#include "hexapod/core/periodic_gait.hpp"

#include <algorithm>
#include <cmath>

namespace hexapod {
namespace {

double frac(double x) { return x - std::floor(x); }
constexpr double kEps = 1e-9;  // phases within this of a swing's end count as landed (rounding of 5/6 and 1/6)

// Height of a stepping foot going from lift l0 to l1 (m) with clearance h at mid-step: the
// swing's h sin(pi tau) when both ends are on the ground.
double step_lift(double l0, double l1, double tau, double h) {
  if (tau <= 0.0) return l0;
  if (tau >= 1.0) return l1;  // exactly: a foot down is down
  return (1.0 - tau) * l0 + tau * l1 + std::max(0.0, h - std::max(l0, l1)) * std::sin(M_PI * tau);
}

Stroke scaled(const Stroke& xi, double k) { return {k * xi.dx, k * xi.dy, k * xi.dpsi}; }

}  // namespace

const char* to_string(GaitKind g) {
  switch (g) {
    case GaitKind::kTripod: return "tripod";
    case GaitKind::kRipple: return "ripple";
    case GaitKind::kWave: return "wave";
  }
  return "unknown";
}

double swing_fraction(GaitKind g) {
  switch (g) {
    case GaitKind::kRipple: return 1.0 / 3.0;
    case GaitKind::kWave: return 1.0 / 6.0;
    default: return 0.5;
  }
}

// Each side from rear to front (a metachronal wave). Wave: left then right, one leg at a time.
// Ripple: the sides half a cycle apart, a third of a cycle between neighbours on a side.
std::array<double, kLegs> phase_offsets(const RobotModel& model, GaitKind g) {
  std::array<double, kLegs> phi{};
  for (std::size_t i = 0; i < kLegs; ++i) {
    const Vec3 p = neutral_foot(model, i);
    const bool right = p.x() > 0.0;  // X0 points to the robot's right, Y0 forward
    int rank = 0;                     // 0 rear, 1 middle, 2 front on its side
    for (std::size_t j = 0; j < kLegs; ++j) {
      const Vec3 q = neutral_foot(model, j);
      if (j != i && (q.x() > 0.0) == right && q.y() < p.y()) ++rank;
    }
    phi[i] = g == GaitKind::kWave ? (right ? 3 + rank : rank) / 6.0 : frac(rank / 3.0 + (right ? 0.5 : 0.0));
  }
  return phi;
}

PeriodicGait::PeriodicGait(const RobotModel& model, GaitKind kind)
    : model_(model), kind_(kind), sigma_(swing_fraction(kind)), phi_(phase_offsets(model, kind)) {
  for (std::size_t i = 0; i < kLegs; ++i) {
    order_[i] = i;
    p_n_[i] = neutral_foot(model, i);
  }
  std::stable_sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) { return phi_[a] < phi_[b]; });
  group_size_ = static_cast<std::size_t>(std::lround(kLegs * sigma_));
  p_ = p_n_;
}

// The swing window [a, b) of a leg's phase: sigma shortened by the hand-over at both ends.
double PeriodicGait::swing_begin() const { return 0.5 * handover_ / period_; }
double PeriodicGait::swing_end() const { return sigma_ - 0.5 * handover_ / period_; }
// Fraction of a stroke from the centre to where a foot lands: a support lasts beta T plus the
// hand-over, at the body's rate of one stroke per beta T.
double PeriodicGait::reach() const { return 0.5 * (1.0 - sigma_ + handover_ / period_) / (1.0 - sigma_); }

bool PeriodicGait::in_swing(std::size_t leg, double c) const {
  const double psi = frac(c - phi_[leg]);
  return psi >= swing_begin() - kEps && psi < swing_end() - kEps;
}

bool PeriodicGait::moving(std::size_t leg) const {
  if (state_ != State::kStepIn && state_ != State::kStepOut) return false;
  const double slot = sigma_ * period_;
  const std::size_t g = std::min<std::size_t>(static_cast<std::size_t>(t_ / slot), kLegs / group_size_ - 1);
  const std::size_t k = state_ == State::kStepIn ? g : kLegs / group_size_ - 1 - g;
  for (std::size_t n = k * group_size_; n < (k + 1) * group_size_; ++n)
    if (order_[n] == leg) return from_[leg] != to_[leg] || lift_from_[leg] != lift_to_[leg];
  return false;
}

Vec3 PeriodicGait::landing(std::size_t leg) const { return foot_on_stroke(xi_, p_n_[leg], reach()); }

// The feet at cycle phase 0 of a steady walk with stroke xi.
void PeriodicGait::start_state(const Stroke& xi, Feet& p, std::array<double, kLegs>& lift, Feet& p_lo) const {
  for (std::size_t i = 0; i < kLegs; ++i) {
    const double psi = frac(-phi_[i]), a = swing_begin(), b = swing_end(), r = reach();
    p_lo[i] = foot_on_stroke(xi, p_n_[i], -r);
    if (psi >= a - kEps && psi < b - kEps) {
      const double tau = std::max(0.0, psi - a) / (b - a);
      p[i] = p_lo[i] + tau * (foot_on_stroke(xi, p_n_[i], r) - p_lo[i]);
      lift[i] = height_ * std::sin(M_PI * tau);
    } else {  // supporting since its landing at phase b, one stroke per beta T
      double since = psi - b;
      if (since < -kEps) since += 1.0;  // landed in the previous cycle
      p[i] = foot_on_stroke(xi, p_n_[i], r - std::max(since, 0.0) / (1.0 - sigma_));
      lift[i] = 0.0;
    }
  }
}

void PeriodicGait::start(double period, double height, const Stroke& xi) {
  period_ = period;
  handover_ = std::min(model_.gait.handover, 0.25 * sigma_ * period);
  height_ = height;
  xi_ = xi;
  has_next_ = stop_requested_ = false;
  Feet p_lo;
  from_ = p_n_;
  lift_from_.fill(0.0);
  start_state(xi, to_, lift_to_, p_lo);
  p_ = p_n_;
  lift_.fill(0.0);
  cycles_ = 0;
  c_ = t_ = 0.0;
  state_ = State::kStepIn;
}

void PeriodicGait::change(double period, const Stroke& xi) {
  // handover_ follows the new period at the cycle start, with it.
  next_period_ = period;
  next_xi_ = xi;
  has_next_ = true;
}

void PeriodicGait::reset() {
  p_ = p_n_;
  lift_.fill(0.0);
  state_ = State::kIdle;
  stop_requested_ = has_next_ = false;
}

bool PeriodicGait::supporting(std::size_t leg) const {
  if (state_ == State::kWalk) return !in_swing(leg, c_);
  return lift_[leg] == 0.0 && !moving(leg);
}

void PeriodicGait::hold() {
  lift_.fill(0.0);
  state_ = State::kIdle;
}

// Stepping in or out: the group of the current slot moves from from_ to to_; the body is still.
void PeriodicGait::step_group(double dt, bool out, Feet& feet) {
  const double slot = sigma_ * period_;
  const std::size_t groups = kLegs / group_size_;
  t_ += dt;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t k = out ? groups - 1 - g : g;
    const double tau = std::clamp((t_ - static_cast<double>(g) * slot) / slot, 0.0, 1.0);
    for (std::size_t n = k * group_size_; n < (k + 1) * group_size_; ++n) {
      const std::size_t i = order_[n];
      p_[i] = from_[i] + tau * (to_[i] - from_[i]);
      const bool still = from_[i] == to_[i] && lift_from_[i] == lift_to_[i];
      lift_[i] = still ? lift_to_[i] : step_lift(lift_from_[i], lift_to_[i], tau, height_);
    }
  }
  for (std::size_t i = 0; i < kLegs; ++i) feet[i] = p_[i] + Vec3(0.0, 0.0, lift_[i]);
}

void PeriodicGait::walk(double dt, Feet& feet) {
  const double c1 = c_ + dt / period_;
  // The body moves by dt / (beta T) of a stroke: support feet move by its inverse, unless one
  // would leave its workspace.
  const Stroke back = scaled(xi_, -dt / ((1.0 - sigma_) * period_));
  Feet moved = p_;
  bool reachable = true;
  for (std::size_t i = 0; i < kLegs; ++i) {
    if (in_swing(i, c_)) continue;
    moved[i] = foot_on_stroke(back, p_[i], 1.0);
    LegAngles q{};
    if (leg_inverse(model_.legs[i], moved[i], q) != IkStatus::kOk) reachable = false;
  }
  if (reachable) {
    for (std::size_t i = 0; i < kLegs; ++i)
      if (!in_swing(i, c_)) p_[i] = moved[i];
  } else {
    ++body_stalls_;
  }
  const double a = swing_begin(), b = swing_end();
  for (std::size_t i = 0; i < kLegs; ++i) {
    if (!in_swing(i, c_)) continue;
    // Swinging: the rest of the way to the landing, in proportion to the swing time left.
    const double psi0 = std::max(frac(c_ - phi_[i]), a), psi1 = psi0 + dt / period_;
    const double tau0 = (psi0 - a) / (b - a), tau1 = psi1 >= b - kEps ? 1.0 : (psi1 - a) / (b - a);
    p_[i] += (tau1 - tau0) / (1.0 - tau0) * (landing(i) - p_[i]);
    lift_[i] = tau1 >= 1.0 ? 0.0 : height_ * std::sin(M_PI * tau1);
  }
  c_ = c1;
  if (c_ >= 1.0) {
    c_ = frac(c_);
    ++cycles_;
    if (has_next_) {
      xi_ = next_xi_;
      period_ = next_period_;
      handover_ = std::min(model_.gait.handover, 0.25 * sigma_ * period_);
      has_next_ = false;
    }
    if (stop_requested_) {
      stop_requested_ = false;
      from_ = p_;
      lift_from_ = lift_;
      to_ = p_n_;
      lift_to_.fill(0.0);
      t_ = 0.0;
      state_ = State::kStepOut;
    }
  }
  for (std::size_t i = 0; i < kLegs; ++i) feet[i] = p_[i] + Vec3(0.0, 0.0, lift_[i]);
}

bool PeriodicGait::update(double dt, Feet& feet) {
  switch (state_) {
    case State::kIdle:
      for (std::size_t i = 0; i < kLegs; ++i) feet[i] = p_[i];
      return false;
    case State::kStepIn:
      step_group(dt, false, feet);
      if (t_ >= period_) {
        p_ = to_;
        lift_ = lift_to_;
        c_ = 0.0;
        state_ = State::kWalk;
        if (stop_requested_) {  // straight back out, from the cycle start
          stop_requested_ = false;
          from_ = p_;
          lift_from_ = lift_;
          to_ = p_n_;
          lift_to_.fill(0.0);
          t_ = 0.0;
          state_ = State::kStepOut;
        }
      }
      return false;
    case State::kWalk:
      walk(dt, feet);
      return false;
    case State::kStepOut:
      step_group(dt, true, feet);
      if (t_ >= period_) {
        p_ = p_n_;
        lift_.fill(0.0);
        state_ = State::kIdle;
        for (std::size_t i = 0; i < kLegs; ++i) feet[i] = p_[i];
        return true;
      }
      return false;
  }
  return false;
}

}  // namespace hexapod
