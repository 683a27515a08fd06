#include "hexapod/supervisor/sensor_watch.hpp"

namespace hexapod::supervisor {

const char* to_string(SensorFault f) {
  switch (f) {
    case SensorFault::kNone: return "none";
    case SensorFault::kJointStates: return "joint states missed their deadline";
    case SensorFault::kImu: return "IMU missed its deadline";
  }
  return "unknown";
}

SensorWatch::SensorWatch(double period, bool lockstep, double lockstep_timeout)
    : limit_(kMissedPeriods * period), js_limit_(lockstep ? lockstep_timeout : kMissedPeriods * period), lockstep_(lockstep) {}

void SensorWatch::joint_state(double now, double stamp) {
  if (first_js_ < 0.0) {
    first_js_ = now;
    first_js_stamp_ = stamp;
  }
  last_js_ = now;
  last_js_stamp_ = stamp;
}

void SensorWatch::imu(double now, double stamp) {
  last_imu_ = now;
  last_imu_stamp_ = stamp;
}

double SensorWatch::imu_age(double now) const {
  if (lockstep_) return last_js_stamp_ - (last_imu_stamp_ < 0.0 ? first_js_stamp_ : last_imu_stamp_);
  return now - (last_imu_ < 0.0 ? first_js_ : last_imu_);
}

SensorFault SensorWatch::check(double now) const {
  if (last_js_ < 0.0) return SensorFault::kNone;  // nothing yet: not started, not a gap
  if (now - last_js_ > js_limit_) return SensorFault::kJointStates;
  if (imu_age(now) > limit_) return SensorFault::kImu;
  return SensorFault::kNone;
}

Refusal admission(GaitCommandType type, bool hardware_fault, SensorFault sensors) {
  if (type != GaitCommandType::kWalk && type != GaitCommandType::kStand) return Refusal::kNone;
  if (hardware_fault) return Refusal::kHardwareFault;
  if (sensors != SensorFault::kNone) return Refusal::kSensorMissing;
  return Refusal::kNone;
}

}  // namespace hexapod::supervisor
