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
#pragma once

#include <array>
#include <cstdint>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/model.hpp"

namespace hexapod {

enum class GaitPhase : std::uint8_t { kRelaxed = 0, kStand = 1, kStep2 = 2, kStep3 = 3, kStep4 = 4, kHold = 5 };
enum class GaitCommandType : std::uint8_t { kStand = 0, kWalk = 1, kStop = 2, kRelax = 3 };
enum class SupportSet : std::uint8_t { kAll = 0, kSetA = 1, kSetB = 2, kNone = 3 };

const char* to_string(GaitPhase p);
const char* to_string(GaitCommandType c);

struct GaitParams {
  double step_length = 0.0;  // m
  double step_height = 0.0;  // m
  double period = 0.0;       // s
};

// Bounds a walk command must respect (beyond the leg workspace, checked with the IK).
inline constexpr double kMaxPeriod = 30.0;      // s
inline constexpr double kMinPeriod = 0.3;       // s
inline constexpr double kMaxStepHeight = 0.08;  // m

// The kind of a refusal, for counting and for policy (the text says the values).
enum class Refusal : std::uint8_t {
  kNone,
  kUnknownCommand,
  kUnknownController,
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
  std::array<char, 160> reason{};
  const char* why() const { return reason.data(); }
};

using FootTargets = std::array<Vec3, kLegs>;  // in {0}

class TripodGait {
 public:
  explicit TripodGait(const RobotModel& model);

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
  bool controller_active() const { return phase_ == GaitPhase::kStep2 || phase_ == GaitPhase::kStep4; }
  std::uint32_t cycles() const { return cycles_; }
  const char* fault_reason() const { return fault_reason_; }  // nullptr when no fault
  const GaitParams& params() const { return params_; }
  double phase_time() const { return t_; }

 private:
  double duration(GaitPhase p) const;
  void enter(GaitPhase p);
  void foot(std::size_t leg, double s, double lift, FootTargets& feet) const;

  const RobotModel& model_;
  GaitPhase phase_ = GaitPhase::kRelaxed;
  GaitParams params_;
  bool guard_enabled_ = false;
  bool guard_waiting_ = false;
  bool stop_requested_ = false;
  double t_ = 0.0;        // time in the current phase (s)
  double guard_t_ = 0.0;  // time spent waiting for the COG (s)
  std::uint32_t cycles_ = 0;
  std::array<double, kLegs> s_{};  // last offset of each foot along Y0 (m)
  const char* fault_reason_ = nullptr;
};

}  // namespace hexapod
