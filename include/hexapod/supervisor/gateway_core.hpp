// The gateway's last-line policy without DDS, one cycle at a time, in the manner of ros2_control's
// read/update/write: what the servos get from the joint commands taken, the hardware's results,
// the control service's gait and the command writers. The DDS service (service/gateway.cpp) is a
// shell that feeds it, the study's in-process loop (experiment/inproc.cpp) another;
// tests/supervisor drives it with a fault-injecting HardwareInterface.
//
// Command watchdog (docs/topics-and-qos.md, "Deadlines and faults"):
//   before the first valid command     -> WAITING: no motion; hold_at_start false: torque off;
//                                          true: torque on at the measured position
//   no valid command for 3 periods     -> HOLD: keep the last safe goal
//   no valid command for safe_timeout  -> SAFE: to the standing pose (rate-limited), then with
//                                          safe_relax torque off
//   a valid command                    -> ACTIVE
// Over every mode: a hardware fault (read() kFault, or a write that did not go out) holds the
// last safe goal until it clears; so does a second joint-command writer; with follow_gait, torque
// is on only while the control service's gait is out of RELAX, except that a new control service
// reporting RELAX while torque is on (a restart) holds the last goal until it stands.
// Every hold with torque on (HOLD, SAFE, a fault, a second writer, a new control, waiting with
// torque on) has a bound, hold_limit: past it the gateway sits the robot down (PlannedSit: the
// feet stay, the body goes down along the vertical at sit_speed), then turns torque off, and stays
// so until a RELAX is commanded (follow_gait) or the gateway restarts.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hexapod/hw/hardware.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/hw/safety.hpp"
#include "hexapod/supervisor/planned_sit.hpp"

namespace hexapod::supervisor {

enum class CommandMode : std::uint8_t { kWaiting, kActive, kHold, kSafe };
const char* to_string(CommandMode m);

// Why this cycle's targets are not the commanded goal (kNone: they are).
enum class HoldReason : std::uint8_t {
  kNone,
  kNoCommandYet,    // WAITING
  kCommandsSilent,  // HOLD
  kSafeState,       // SAFE
  kHardwareFault,   // read() reported kFault
  kWriteFailed,     // write() did not go out (timeout, bus error, fault)
  kSecondWriter,    // two joint-command writers: follow neither
  kGaitRelaxed,     // follow_gait and the gait is in RELAX: torque off
  kNewControl,      // follow_gait: a new control service reports RELAX while torque is on: hold
  kPlannedSit,      // a hold outlasted hold_limit: sitting down, then torque off (sit_cause() says which)
};
const char* to_string(HoldReason r);

struct GatewayPolicy {
  double period = 0.02;        // s, one cycle
  double safe_timeout = 1.0;   // s without a valid command before SAFE
  bool safe_relax = false;     // SAFE ends with torque off (safe_state "relax")
  bool hold_at_start = false;  // WAITING holds torque on at the measured position (at_start "hold")
  bool follow_gait = true;     // torque only while the gait is out of RELAX (at_start "relax")
  double speed_fraction = 0.8; // of each servo's speed, for the safety filter
  double hold_limit = 10.0;    // s, longest hold with torque on before the planned sit
  double sit_speed = 0.02;     // m/s, the body's descent in the planned sit
  double sit_height = 0.04;    // m, chest centre above the feet's plane where the sit ends
};

class GatewayCore {
 public:
  GatewayCore(const RobotModel& model, hw::HardwareInterface& hw, GatewayPolicy policy);

  // Reads the robot once and starts from where its joints are. A joint whose position is unknown
  // turns hold_at_start off (torque stays off until the first command); unknown_joints says how many.
  // Hardware that reports torque on (torque_found_on) is held there, torque on: hold_at_start, and
  // with follow_gait the new-control hold, which a commanded RELAX ends with torque off.
  hw::HwResult start(hw::RobotState& state);
  std::size_t unknown_joints() const { return unknown_joints_; }
  bool torque_adopted() const { return torque_adopted_; }  // until that hold ends

  void command(const JointVector& goal, double now);  // a valid joint command, taken at now (s)
  // The control service's GaitState: out of RELAX? new_writer: from another writer than the last
  // one (a restarted control); relax_commanded: it carries a newly accepted command and is relaxed.
  // A new control starting relaxed does not drop a standing robot: the last goal is held, torque
  // on, until that control's gait leaves RELAX or it accepts a command that leaves it relaxed.
  void gait(bool active, bool new_writer = false, bool relax_commanded = false);
  bool new_control_hold() const { return new_control_hold_; }
  void second_writer(bool conflicted);

  bool sitting() const { return sitting_; }        // the planned sit began (until RELAX ends it)
  bool seated() const { return seated_; }          // it ended: torque off
  HoldReason sit_cause() const { return sit_cause_; }  // the hold that outlasted hold_limit
  const PlannedSit& sit() const { return sit_; }
  double held_since() const { return held_since_; }  // s (the cycle clock) the hold began; -1: none

  struct Cycle {
    hw::HwResult write = hw::HwResult::kOk, read = hw::HwResult::kOk;
    bool mode_changed = false;   // mode() differs from the last cycle's
    bool fault_changed = false;  // faulted() differs from the last cycle's
    bool sit_changed = false;    // the planned sit began, ended seated, or was ended by a RELAX
  };
  // One cycle at now (s, the watchdog's clock): targets, safety filter, write(), read() at
  // backend_time, fault latch.
  Cycle cycle(double now, double backend_time, hw::RobotState& state);
  // Shutdown: one rate-limited step towards the standing pose (torque on); true once there.
  bool step_to_stand(double backend_time, hw::RobotState& state);

  CommandMode mode() const { return mode_; }
  HoldReason reason() const { return reason_; }
  bool faulted() const { return fault_ != HoldReason::kNone; }
  HoldReason fault() const { return fault_; }  // kHardwareFault, kWriteFailed or kNone
  bool relaxed() const { return relaxed_; }     // torque off because nothing asks for motion
  double silence(double now) const { return last_command_ < 0.0 ? now : now - last_command_; }
  const hw::JointTargets& targets() const { return targets_; }
  const hw::SafetyFilter& safety() const { return safety_; }
  const JointVector& stand() const { return stand_; }
  const GatewayPolicy& policy() const { return p_; }

 private:
  void choose_targets(double now);
  void bound_hold(double now);

  const RobotModel& model_;
  hw::HardwareInterface& hw_;
  GatewayPolicy p_;
  hw::SafetyFilter safety_;
  JointVector stand_{}, goal_{};
  hw::JointTargets targets_;
  CommandMode mode_ = CommandMode::kWaiting;
  HoldReason reason_ = HoldReason::kNoCommandYet, fault_ = HoldReason::kNone;
  double last_command_ = -1.0;
  bool gait_active_ = false, conflicted_ = false, relaxed_ = false;
  bool new_control_hold_ = false;  // see gait()
  bool torque_adopted_ = false;    // see start()
  std::size_t unknown_joints_ = 0;
  double held_since_ = -1.0;       // s, start of the current hold with torque on; -1: none
  PlannedSit sit_;
  bool sitting_ = false, seated_ = false;
  bool sit_seen_ = false;  // sitting_ at the end of the last cycle (a RELAX between cycles ends it)
  double sit_start_ = 0.0;
  HoldReason sit_cause_ = HoldReason::kNone;
  Vec3 up_{0.0, 0.0, 1.0};  // the vertical in {0}, from the last valid IMU sample
};

// The control service's GaitState as the gateway takes it (follow_gait): feeds GatewayCore::gait()
// with what the sample means. A new writer is a restarted control; a verdict is a newly accepted
// or refused command (a new id, or any id from a new writer).
class GaitStateWatch {
 public:
  using Writer = std::array<std::uint8_t, 16>;  // the sample's publication handle
  void see(GatewayCore& core, const Writer& writer, bool relaxed, std::uint32_t last_command_id, bool accepted);

 private:
  bool seen_ = false;
  Writer writer_{};
  std::uint32_t last_command_ = 0;
};

// The gateway's own status on /diagnostics: its level is a contract, since the control service
// holds its gait on ERROR (a hardware fault, the backend closed, a second joint-command writer);
// WARN while commands are not followed or a backend cycle failed.
// fault (GatewayStatus.FAULT_*): why ERROR, the typed half of the contract; kNone below ERROR.
enum class GatewayFault : std::uint8_t { kNone = 0, kHardware = 1, kBackendClosed = 2, kSecondWriter = 3, kPlannedSit = 4 };
struct GatewayHealth {
  hw::DiagLevel level = hw::DiagLevel::kOk;
  GatewayFault fault = GatewayFault::kNone;
  std::string message;
};
GatewayHealth gateway_health(const GatewayCore& core, const std::string& fault_text, hw::HwResult last_read,
                             bool second_writer, const std::string& writers, const std::string& insecure_warning);

}  // namespace hexapod::supervisor
