// Ripple and wave gaits: each leg swings for a fraction sigma of the cycle T, at its own phase
// offset phi_i, and supports for the rest (duty factor beta = 1 - sigma). Every support foot
// travels one stroke xi (gait.hpp) in beta T, so the body's rate is xi / (beta T):
//   ripple: sigma = 1/3, one leg per side in the air, the sides half a cycle apart (4 feet down);
//   wave:   sigma = 1/6, one leg at a time, rear to front, left side then right (5 feet down).
// Feet are state, moved each tick: support feet by the inverse of the body's motion (they stay
// put on the ground whatever the stroke, also while it changes), swing feet towards where the
// stroke centres their next support (exp(xi/2) p_n). With a constant stroke this is exactly
// exp(u xi) p_n of the tripod. The body does not move on a tick that would take a support foot
// out of reach (after a stroke change); the clock goes on, so that foot's swing comes.
// Hand-over: a foot lands handover/2 early and the next lifts handover/2 late, so that a landing
// the servos' lag makes late does not leave fewer feet down than the gait's plan.
// Starting and stopping are at safe phases with the body still: stepping in, the legs move from
// the stance to the cycle's start state in groups that swing together in the gait itself;
// stepping out (from the start of a cycle) is the reverse. Each takes one period.
#pragma once

#include <array>
#include <cstdint>

#include "hexapod/core/model.hpp"
#include "hexapod/core/stroke.hpp"

namespace hexapod {

// Fraction of a cycle a foot is in the air.
double swing_fraction(GaitKind g);
// Phase offset phi_i of each leg's lift-off (fraction of a cycle), from the legs' geometry.
std::array<double, kLegs> phase_offsets(const RobotModel& model, GaitKind g);

class PeriodicGait {
 public:
  enum class State : std::uint8_t { kIdle, kStepIn, kWalk, kStepOut };
  using Feet = std::array<Vec3, kLegs>;

  PeriodicGait(const RobotModel& model, GaitKind kind);

  // From the stance (every foot at p_n): step in, then walk with stroke xi.
  void start(double period, double height, const Stroke& xi);
  // A new stroke (and period) from the next cycle start.
  void change(double period, const Stroke& xi);
  void request_stop() { stop_requested_ = true; }
  void cancel_stop() { stop_requested_ = false; }  // a walk before the stop was taken
  // Feet put down where they are; the gait is idle until started again.
  void hold();
  // Idle in the stance (every foot at p_n).
  void reset();
  // Advances by dt (s). Returns true on the tick stepping out ends (every foot at p_n).
  bool update(double dt, Feet& feet);

  State state() const { return state_; }
  GaitKind kind() const { return kind_; }
  bool supporting(std::size_t leg) const;
  std::uint32_t cycles() const { return cycles_; }
  std::uint64_t body_stalls() const { return body_stalls_; }  // ticks the body waited for a foot
  double cycle_phase() const { return c_; }
  // Where a foot lands and lifts off, as a fraction of the stroke (+- this): 1/2 without a
  // hand-over; more with one, as the support lasts longer at the same body rate.
  double reach() const;

 private:
  bool in_swing(std::size_t leg, double c) const;
  double swing_begin() const;
  double swing_end() const;
  bool moving(std::size_t leg) const;  // stepping in or out now
  void start_state(const Stroke& xi, Feet& p, std::array<double, kLegs>& lift, Feet& p_lo) const;
  void step_group(double dt, bool out, Feet& feet);
  void walk(double dt, Feet& feet);
  Vec3 landing(std::size_t leg) const;

  const RobotModel& model_;
  GaitKind kind_;
  double sigma_;
  std::array<double, kLegs> phi_{};
  std::array<std::size_t, kLegs> order_{};  // legs by phi: groups of 6 sigma legs step together
  std::size_t group_size_ = 1;
  std::array<Vec3, kLegs> p_n_{};

  State state_ = State::kIdle;
  double period_ = 1.0, height_ = 0.0;
  double handover_ = 0.0;  // s both feet of a hand-over are down (robot description: gait.handover)
  Stroke xi_, next_xi_;
  double next_period_ = 1.0;
  bool has_next_ = false;
  bool stop_requested_ = false;
  double c_ = 0.0;  // cycle phase in [0, 1)
  double t_ = 0.0;  // time stepping in or out (s)
  Feet p_{};        // ground position of each foot in {0} (z: the stance's)
  std::array<double, kLegs> lift_{};  // m above p_
  Feet from_{}, to_{};                // stepping: each leg's start and end
  std::array<double, kLegs> lift_from_{}, lift_to_{};
  std::uint32_t cycles_ = 0;
  std::uint64_t body_stalls_ = 0;
};

}  // namespace hexapod
