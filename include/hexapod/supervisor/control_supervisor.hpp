// The control service's policy without DDS, around the control core: what a joint state, an IMU
// sample, a gait command, a cmd_vel Twist and the gateway's status do to the gait, and what the
// GaitState says. The DDS service (service/control.cpp) decodes the messages and feeds it; the
// study's in-process loop (experiment/inproc.cpp) feeds it directly; tests/supervisor drives it
// with times and stamps.
//
//   joint state   a repeated stamp (a lockstep resend) is answered with the last goal, no second
//                 tick; otherwise dt from the stamps (a jump or a gateway restart: one period), the
//                 robot clock, the walk lease (an expired WALK stops at the next safe phase), a tick
//   gait command  admission by the faults (sensor_watch.hpp), then the gait's own checks; an
//                 accepted WALK starts a lease, a RENEW of the running walk's id extends it (and
//                 nothing else: a renewal never restarts a walk), anything else ends it; a RENEW
//                 is a verdict only when refused for the last command's own walk
//   cmd_vel       a WALK at the Twist on a lease of kCmdVelTimeout; a zero Twist stops
// Leases run on the caller's clock (now, s): a walk needs a live sender, whatever the robot's
// clock does (a lockstep simulation runs faster or slower than the wall).
//   gateway       its status at ERROR latches a hardware fault: the gait holds, STAND and WALK are
//                 refused until the status clears, walking resumes only on a new command
//   sensor writers two writers of joint_states or imu alive at once (a second gateway on this
//                 namespace, sensor_writers.hpp) is a hardware fault the same way, until one is left
//   GaitState     the fault by priority: hardware, then missing sensor data, then the gait's own;
//                 at most one verdict per period (a command storm costs one publication a period)
#pragma once

#include <cstdint>
#include <string>

#include "hexapod/core/control_core.hpp"
#include "hexapod/supervisor/sensor_watch.hpp"
#include "hexapod/supervisor/sensor_writers.hpp"

namespace hexapod::supervisor {

// WALK leases (GaitCommand.lease_duration), s: 0 on the wire means kDefaultWalkLease. A few
// seconds at most: an operator whose link drops stops the robot within one lease.
inline constexpr double kDefaultWalkLease = 2.0;
inline constexpr double kMaxWalkLease = 5.0;
// cmd_vel: a Twist walks for this long (s) unless another renews it.
inline constexpr double kCmdVelTimeout = 0.5;

struct GaitRequest {
  GaitCommandType type = GaitCommandType::kStand;
  GaitParams params;
  ControllerMode controller = ControllerMode::kNone;
  double lease = kDefaultWalkLease;  // WALK, RENEW: s, the wire's 0 resolved to kDefaultWalkLease
  bool renew = false;                // RENEW (type kWalk): extend the lease of the walk with this id
};

// What the GaitState carries.
struct GaitReport {
  GaitPhase phase = GaitPhase::kRelaxed;
  std::uint32_t cycles = 0;
  GaitKind gait = GaitKind::kTripod;
  ControllerMode controller = ControllerMode::kNone;
  std::uint32_t last_command_id = 0;
  bool last_accepted = false;
  std::string reason;            // the last command's refusal, empty when accepted
  const char* fault = nullptr;   // null: no fault
};

enum class SensorStream : std::uint8_t { kJointStates, kImu };

struct SupervisorOptions {
  double period = 0.02;           // s, the loop's
  bool lockstep = false;          // sensor ages on the stamps (SensorWatch)
  double lockstep_timeout = 2.0;  // s of wall time without joint states before a fault, lockstep
};

class ControlSupervisor {
 public:
  ControlSupervisor(const RobotModel& model, ControllerMode controller, const GainSchedule* fuzzy, PostureOptions posture,
                    SupervisorOptions options);

  // A valid IMU sample at wall time now (s): its stamp (s) and attitude (rad, Eq. 7).
  void imu(double now, double stamp, double gamma, double beta);

  enum class Answer : std::uint8_t { kTicked, kRepeated };
  // A valid joint state at now, stamped stamp_ns: goal and s are this period's (kRepeated: the
  // last tick's goal stands; s untouched).
  Answer joint_state(double now, std::int64_t stamp_ns, const JointVector& q, JointVector& goal, Stability& s);

  // A gait command at now: id from the wire, req decoded (decode_error empty) or not. Returns the
  // refusal's text, empty when accepted, and its kind; recorded as the last verdict.
  std::string command(double now, std::uint32_t id, const GaitRequest& req, const std::string& decode_error, Refusal& kind);
  // A cmd_vel Twist at now (m/s, m/s, rad/s in base_link); finite: its other components are
  // finite. Returns the refusal's text, empty when accepted; not a verdict (counted by the caller).
  // lease_started: set true when an accepted Twist starts a walk no cmd_vel lease was running for
  // (the caller logs who sent it), false otherwise.
  std::string cmd_vel(double now, double vx, double vy, double yaw_rate, bool finite, Refusal& kind,
                      bool* lease_started = nullptr);

  // This robot's gateway status: ERROR (error) with its message. True when the fault latch changed.
  bool gateway_status(bool error, const std::string& message);
  // The sensor watchdog at now. True when a sensor fault began or ended.
  bool watch_sensors(double now);

  // The writer (its GUID's bytes) of a joint state or IMU sample taken at now, valid or not. True
  // when it is new: name_writer() it, the name /diagnostics and the log give.
  bool sensor_writer(SensorStream stream, const SensorWriters::Key& writer, double now);
  void name_writer(SensorStream stream, const SensorWriters::Key& writer, std::string description);
  // Two writers of one stream at once latch a hardware fault (gait holds, STAND and WALK refused)
  // until one writer is left. True when it began or ended.
  bool watch_writers(double now);
  bool writers_fault() const { return writers_fault_; }
  const std::string& writers_reason() const { return writers_reason_; }  // names the writers

  // The GaitState is due: a verdict waits and a period has passed since the last one went out.
  bool verdict_due(double now);
  // The phase differs from the last report's, or a fault began or ended since then.
  bool changed() const { return core_.gait().phase() != last_phase_ || fault_changed_; }
  // The GaitState to publish now; the pending verdict and the changes count as reported.
  GaitReport report();

  // The study's guard-only baseline: the step 2 guard with no compensation (ControlCore).
  void set_guard_always(bool on) { core_.set_guard_always(on); }

  bool hardware_fault() const { return hw_fault_; }
  SensorFault sensor_fault() const { return sensor_fault_; }
  const char* fault_reason() const;  // by priority; null: none
  const ControlCore& core() const { return core_; }
  const SensorWatch& sensors() const { return sensors_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t repeated_states() const { return repeated_; }
  std::uint64_t leases_expired() const { return leases_expired_; }
  std::uint64_t renewals() const { return renewals_; }
  double robot_time() const { return robot_time_; }  // s: the joint states' stamp steps summed

 private:
  std::string apply(double now, const GaitRequest& req, Refusal& kind);
  std::string renew(double now, std::uint32_t id, double lease, Refusal& kind);

  const RobotModel& model_;
  ControlCore core_;
  SupervisorOptions o_;
  SensorWatch sensors_;
  double gamma_ = 0.0, beta_ = 0.0;
  std::int64_t last_stamp_ns_ = -1;
  double robot_time_ = 0.0;
  double lease_end_ = -1.0;     // now at which the walk stops; < 0: no walk lease running
  std::uint32_t walk_id_ = 0;   // the running walk's command id (0: none, or cmd_vel's)
  bool hw_fault_ = false;
  std::string hw_fault_reason_;  // the gait holds a pointer to it: only reassigned with core_.sensor_fault()
  SensorWriters js_writers_{"joint_states"}, imu_writers_{"imu"};
  bool writers_fault_ = false;
  std::string writers_reason_;  // as hw_fault_reason_: only reassigned with core_.sensor_fault()
  bool cmd_vel_lease_ = false;  // the running walk lease is cmd_vel's
  SensorFault sensor_fault_ = SensorFault::kNone;
  bool fault_changed_ = false;
  GaitPhase last_phase_ = GaitPhase::kRelaxed;
  std::uint32_t last_command_id_ = 0;
  bool last_accepted_ = false;
  std::string last_reason_;
  bool verdict_pending_ = false;
  double last_verdict_ = -1.0;
  std::uint64_t ticks_ = 0, repeated_ = 0, leases_expired_ = 0, renewals_ = 0;
};

}  // namespace hexapod::supervisor
