// The control's fault handling without DDS: when missing sensor data is a fault, and which gait
// commands a fault refuses. ControlSupervisor (control_supervisor.hpp) runs it; tests/supervisor
// drives it with times and stamps.
#pragma once

#include <cstdint>

#include "hexapod/core/gait.hpp"

namespace hexapod::supervisor {

// The services' watchdogs: a stream counts as missing after 3.5 periods without a sample, once 3
// samples in a row have not come. Two lost ones make a gap of 3 periods, which jitter stretches
// past 3.0: the half period keeps a lossy link's pairs of losses from stopping the robot
// (tests/interop/test_lossy_network.cpp). In periods.
inline constexpr double kMissedPeriods = 3.5;

enum class SensorFault : std::uint8_t { kNone, kJointStates, kImu };
const char* to_string(SensorFault f);  // "joint states missed their deadline", ...

// Sensor data older than kMissedPeriods periods is a fault. Real time: ages on the wall clock.
// Lockstep (the gateway steps only when this service answers): the IMU's age on the robot's clock
// (joint-state stamp minus IMU stamp), and joint states after lockstep_timeout of wall time, since
// a host that deschedules a process stalls the simulation, not the data.
class SensorWatch {
 public:
  SensorWatch(double period, bool lockstep, double lockstep_timeout);
  void joint_state(double now, double stamp);  // a valid joint state at wall time now (s), stamp (s)
  void imu(double now, double stamp);          // a valid IMU sample
  double imu_age(double now) const;            // s; the first sample gets the limit from the first joint state
  bool have_imu() const { return last_imu_ >= 0.0; }
  bool stale_imu(double now) const { return !have_imu() || imu_age(now) > limit_; }
  SensorFault check(double now) const;         // joint states first, then the IMU
 private:
  double limit_, js_limit_;
  bool lockstep_;
  double first_js_ = -1.0, last_js_ = -1.0, last_imu_ = -1.0;                // wall s
  double first_js_stamp_ = -1.0, last_js_stamp_ = -1.0, last_imu_stamp_ = -1.0;  // robot s
};

// Admission of a gait command by the faults: STAND and WALK are refused while the gateway reports
// a hardware fault (first: it outlasts a late sample) or sensor data is missing; STOP and RELAX
// always pass. Refusal::kNone: admitted (the gait then checks the command itself).
Refusal admission(GaitCommandType type, bool hardware_fault, SensorFault sensors);

}  // namespace hexapod::supervisor
