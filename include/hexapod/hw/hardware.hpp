// The one interface every hardware backend implements (loopback, MuJoCo sim, Dynamixel bus).
// The gateway loop holds a HardwareInterface and never knows which one. No exceptions cross
// read()/write(): results are an enum class; details go to diagnostics().
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hexapod/core/model.hpp"

namespace hexapod::hw {

// IMU attitude as the paper uses it (Eq. 7): gamma about X, beta about Y, phi about Z.
struct ImuSample {
  double gamma = 0.0;  // rad, roll (X)
  double beta = 0.0;   // rad, pitch (Y)
  double phi = 0.0;    // rad, yaw (Z)
  std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0};  // quaternion w, x, y, z of {0} in {G}
  std::array<double, 3> angular_velocity{};               // rad/s, body frame
  std::array<double, 3> linear_acceleration{};            // m/s^2, body frame, includes gravity
  bool valid = false;
};

struct RobotState {
  double stamp = 0.0;                     // s, backend clock
  std::uint64_t seq = 0;                  // increments every read
  std::array<double, kJoints> position{}; // rad, q in the robot description's joint order
  std::array<double, kJoints> velocity{}; // rad/s
  std::array<double, kJoints> effort{};   // N m (or load fraction on hardware without torque sensing)
  std::array<bool, kLegs> foot_contact{}; // true when the foot touches the ground
  bool contact_known = false;             // false when the backend cannot sense contact
  ImuSample imu;
};

struct JointTargets {
  std::array<double, kJoints> position{};  // rad, goal q
  bool torque_enable = true;               // false: relax (torque off)
};

enum class HwResult {
  kOk,
  kTimeout,   // a device did not answer in time; state holds the last good values
  kBusError,  // corrupt frame, checksum, port error
  kFault,     // device reported a fault (overload, overheating) or the robot overturned
  kClosed,    // the backend is shut down or the port vanished
};

const char* to_string(HwResult r);

enum class DiagLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

struct DiagStatus {
  DiagLevel level = DiagLevel::kOk;
  std::string name;     // e.g. "servo FR2_femur", "imu", "bus"
  std::string message;
  std::string hardware_id;
  std::vector<std::pair<std::string, std::string>> values;
};

class HardwareInterface {
 public:
  virtual ~HardwareInterface() = default;
  // Bring the hardware up (open ports, ping servos, load the model). Returns kOk or why not.
  virtual HwResult start() = 0;
  // Latest state at time now (s, steady clock of the caller). Fills out even on failure (last good).
  virtual HwResult read(double now, RobotState& out) = 0;
  // Executes targets. Callers pass targets through SafetyFilter first (last-line safety). The
  // contract of every backend: a goal that is not finite is refused with kFault and nothing of
  // that write is applied; a goal outside the servo's range is clamped and counted.
  virtual HwResult write(const JointTargets& targets) = 0;
  // After start(): whether the actuators already held torque (servos keep it through a crash of the
  // process that enabled it). The caller then adopts it and holds where the joints are, rather than
  // believing the robot relaxed. Hardware that cannot outlive its process (loopback, sim) says no.
  virtual bool torque_found_on() const { return false; }
  // Move to the safe state (hold or relax, per backend) and release the hardware.
  virtual void stop() = 0;
  // Status for /diagnostics; called at a low rate, may allocate.
  virtual void diagnostics(std::vector<DiagStatus>& out) const = 0;
  virtual const char* name() const = 0;
};

}  // namespace hexapod::hw
