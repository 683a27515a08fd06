// Tripod gait of Section 3.1 (Figs. 5-6). Steps, with s the foot's offset along Y0 from its
// neutral position and L the step length:
//   Step 1 (kStand):  six feet down at s = 0.
//   Step 2:           set B supports, the body is still. With a posture controller, set A lifts
//                     only once the COG is within epsilon of the ideal COG (Fig. 20; a timeout
//                     stops the gait with a fault). Set A swings 0 -> +L/2.          T/4
//   Step 3:           set A supports and thrusts +L/2 -> -L/2 (the body moves L);
//                     set B swings 0 -> +L/2.                                        T/2
//   Step 4:           set B supports and thrusts +L/2 -> 0; set A lifts and swings -L/2 -> 0,
//                     back to the state of step 2.                                   T/4
// Walking repeats 2-3-4; a stop takes effect at the start of step 2, which returns to step 1.
// The posture controller runs from the end of step 3 to the end of step 2 (steps 4 and 2).
//
// Any direction: s is a fraction u of a stroke, the body's motion while a foot goes from +1/2 to
// -1/2 on the ground, a planar twist xi = (dx, dy, dpsi) in {0}. A foot at u is at exp(u xi) p_n
// (p_n its neutral position): a support foot then stays put on the ground for any twist, since the
// body moves along exp(lambda xi) (a straight line, an arc, or a turn on the spot). The paper's walk
// is xi = (0, L, 0); a velocity command gives xi = twist * T / 1.5 (the body moves 1.5 strokes
// per period: 1 in step 3, 1/2 in step 4), so the mean body velocity is the commanded one. A new
// stroke takes effect at the start of step 2, where every foot is at u = 0, whatever the stroke.
//
// Ripple and wave (periodic_gait.hpp) share the commands, checks and faults. Their phases are
// stepping in, walking and stepping out; a new stroke takes effect at a cycle start. A walk in
// another gait goes through step 1 (stand), the one state every gait shares.
#pragma once

#include <array>
#include <cstdint>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/periodic_gait.hpp"
#include "hexapod/core/stroke.hpp"

namespace hexapod {

enum class GaitPhase : std::uint8_t {
  kRelaxed = 0, kStand = 1, kStep2 = 2, kStep3 = 3, kStep4 = 4, kHold = 5,  // the tripod's (and all gaits')
  kStepIn = 6, kWalk = 7, kStepOut = 8,                                    // ripple and wave
};
enum class GaitCommandType : std::uint8_t { kStand = 0, kWalk = 1, kStop = 2, kRelax = 3 };
enum class SupportSet : std::uint8_t { kAll = 0, kSetA = 1, kSetB = 2, kNone = 3, kByLeg = 4 };  // kByLeg: see supporting_legs()

const char* to_string(GaitPhase p);
// A walking phase: the tripod's STEP_2..STEP_4, ripple's and wave's STEP_IN..STEP_OUT.
constexpr bool is_walking(GaitPhase p) {
  return (p >= GaitPhase::kStep2 && p <= GaitPhase::kStep4) || (p >= GaitPhase::kStepIn && p <= GaitPhase::kStepOut);
}
// GaitState.phase and StabilityState.phase carry the enum's value (idl/hexapod_msgs/msg/GaitState.idl).
constexpr bool is_walking(std::uint8_t wire) { return is_walking(static_cast<GaitPhase>(wire)); }
const char* to_string(GaitCommandType c);

// Body velocity in base_link (REP-103: x forward, y left, z up): m/s, m/s, rad/s.
struct BodyTwist {
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
};

struct GaitParams {
  GaitParams() = default;
  GaitParams(double length, double height, double T) : step_length(length), step_height(height), period(T) {}
  double step_length = 0.0;  // m, the paper's straight walk (used when !by_velocity)
  double step_height = 0.0;  // m
  double period = 0.0;       // s
  bool by_velocity = false;  // walk at `twist` instead of step_length straight ahead
  BodyTwist twist;
  GaitKind gait = GaitKind::kTripod;
};

// Strokes the body moves per period: 1.5 in the tripod (1 in step 3, 1/2 in step 4), 1 / beta in
// a periodic gait.
double strokes_per_period(GaitKind g);
// The stroke of a walk: (0, step_length, 0), or the twist times the time of a stroke.
Stroke stroke_of(const GaitParams& p);
// How far the body moves in one cycle of the paper's straight walk, m.
inline double advance_per_cycle(const GaitParams& p) { return strokes_per_period(p.gait) * p.step_length; }

// Bounds a walk command must respect (beyond the leg workspace, checked with the IK).
inline constexpr double kMaxPeriod = 30.0;      // s
inline constexpr double kMinPeriod = 0.3;       // s
inline constexpr double kMaxStepHeight = 0.08;  // m

// The kind of a refusal, for counting and for policy (the text says the values).
enum class Refusal : std::uint8_t {
  kNone,
  kUnknownCommand,
  kUnknownController,
  kUnknownGait,
  kLease,           // lease_duration out of range
  kNotFinite,       // walk parameters NaN or infinite
  kPeriod,
  kStepLength,
  kStepHeight,
  kWorkspace,       // a foot of the step out of reach (IK)
  kRelaxed,         // walk while relaxed: stand first
  kWhileWalking,    // stand while walking: stop first
  kHardwareFault,   // the gateway reports ERROR
  kSensorMissing,   // joint states or IMU missing
};
const char* to_string(Refusal r);  // short names: "period", "unknown command", ...

// Why a command was refused; a fixed buffer so command handling never allocates.
struct CommandResult {
  bool accepted = false;
  Refusal refusal = Refusal::kNone;
  std::array<char, 256> reason{};
  const char* why() const { return reason.data(); }
};

using FootTargets = std::array<Vec3, kLegs>;  // in {0}

class Gait {
 public:
  explicit Gait(const RobotModel& model);

  // Validates and applies a command. Walk parameters are checked for finiteness, bounds and
  // the IK of the extreme foot positions of every leg.
  CommandResult command(GaitCommandType type, const GaitParams& params, bool guard_enabled);

  // Advances by dt (s). cog_error is |ideal COG - projected COG| (m), used by the step 2 guard.
  void update(double dt, double cog_error, FootTargets& feet);

  // Enters kHold (stance held) with a fault reason, e.g. on missing sensor data.
  void fault(const char* reason);
  void clear_fault() { fault_reason_ = nullptr; }

  GaitPhase phase() const { return phase_; }
  bool waiting_for_cog() const { return phase_ == GaitPhase::kStep2 && guard_waiting_; }
  SupportSet support() const;
  std::array<bool, kLegs> supporting_legs() const;
  // Tripod: steps 2 and 4 (the paper's). Ripple and wave: whenever they are in motion.
  bool controller_active() const;
  bool walking() const;  // in a gait's motion: steps 2-4, stepping in, walking or stepping out
  std::uint32_t cycles() const;
  GaitKind kind() const { return params_.gait; }
  const char* fault_reason() const { return fault_reason_; }  // nullptr when no fault
  const GaitParams& params() const { return params_; }
  double phase_time() const { return t_; }

 private:
  bool periodic() const { return params_.gait != GaitKind::kTripod; }
  PeriodicGait& moving() { return params_.gait == GaitKind::kWave ? wave_ : ripple_; }
  const PeriodicGait& moving() const { return params_.gait == GaitKind::kWave ? wave_ : ripple_; }
  void start_walk();
  void update_periodic(double dt, FootTargets& feet);
  double duration(GaitPhase p) const;
  void enter(GaitPhase p);
  void foot(std::size_t leg, double u, double lift, FootTargets& feet) const;

  const RobotModel& model_;
  GaitPhase phase_ = GaitPhase::kRelaxed;
  GaitParams params_;
  Stroke stroke_;           // of params_
  GaitParams pending_;      // a walk's new parameters, taken at the start of step 2
  bool has_pending_ = false;
  GaitParams switch_to_;    // a walk in another gait, started once this one has stopped
  bool switching_ = false;
  bool guard_enabled_ = false;
  bool guard_waiting_ = false;
  bool stop_requested_ = false;
  double t_ = 0.0;        // time in the current phase (s)
  double guard_t_ = 0.0;  // time spent waiting for the COG (s)
  std::uint32_t cycles_ = 0;
  std::array<double, kLegs> s_{};  // last stroke fraction u of each foot
  PeriodicGait ripple_, wave_;
  const char* fault_reason_ = nullptr;
};

}  // namespace hexapod
