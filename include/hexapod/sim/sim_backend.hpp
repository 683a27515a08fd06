// The simulated robot behind the hardware interface: MuJoCo 2.2 physics of the model generated
// from the robot description (mjcf.hpp), servos emulated as the real RX-28/RX-64 (servo.hpp),
// an IMU at the chest centre with seeded Gaussian noise, per-foot contact, overturn detection.
//
// Stepping (fixed physics step, 1 ms by default):
//   kRealtime  read(now) advances physics to `now` (the first read fixes the epoch). The latest
//              command applies, one bus latency after it was written.
//   kLockstep  physics advances only on request: each write() makes the next read() advance
//              exactly one control period (several writes, several periods), or advance(period)
//              advances explicitly (and consumes the pending periods). `now` is ignored.
//              Deterministic: the same seed and commands give bit-identical states.
// read() returns kFault once the robot is overturned (tilt of the body from the slope normal
// beyond overturn_tilt_deg, or the torso touching the ground) or the physics diverged; the
// state is still filled and diagnostics() says why. Nothing here throws across read/write.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hexapod/hw/hardware.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/servo/config.hpp"
#include "hexapod/sim/mjcf.hpp"

namespace hexapod::sim {

class SimWorld;

enum class StepMode { kRealtime, kLockstep };

struct SimOptions {
  double slope_deg = 0.0;            // incline (deg)
  double slope_direction_deg = 0.0;  // uphill direction from the robot's heading (deg, CCW); 0 = faces uphill
  double foot_friction = 0.9;        // mu of the foot pads; holds the standing robot up to about 40 deg
  double control_period = 0.01;      // s, one command period (a multiple of the physics step)
  double physics_step = 0.001;       // s
  int noslip_iterations = 3;         // MuJoCo's no-slip pass (0: off; feet then creep about 0.6 mm/s on 26 deg)
  double bus_latency = -1.0;         // s from write() to the servos; < 0 means one control period
  StepMode mode = StepMode::kRealtime;
  std::uint64_t seed = 1;            // IMU noise
  double imu_angle_noise = 0.0035;   // rad, std dev of gamma, beta, phi (about 0.2 deg)
  double gyro_noise = 0.01;          // rad/s, std dev per axis
  double accel_noise = 0.05;         // m/s^2, std dev per axis
  std::array<double, 3> imu_bias{};  // rad, constant error of gamma, beta, phi (a randomised world's)
  Perturbation truth;                // masses, body COM, rough ground: what the physics differ by
  double overturn_tilt_deg = 45.0;   // body tilt from the slope normal that counts as overturned
  servo::ServoControl servo_control;  // per servo type: control table and backlash (robot.yaml servo_control)
  double max_catch_up = 0.25;        // s, realtime: the longest wall-clock gap simulated in one read

  WorldSpec world() const;  // the MJCF world these options describe
};

enum class OverturnCause { kNone, kTilt, kBodyContact };
const char* to_string(OverturnCause c);

// What the experiment runner records beside the robot state (ground truth, noise-free).
struct SimTelemetry {
  double sim_time = 0.0;                         // s
  std::array<double, 3> body_position{};         // m, chest centre in the world
  std::array<double, 4> body_orientation{1, 0, 0, 0};  // w x y z, {0} in the world
  double tilt_deg = 0.0;       // angle between the body's z axis and the slope normal
  double distance_m = 0.0;     // chest displacement since start along the initial heading (in the slope plane)
  double uphill_m = 0.0;       // chest displacement along the uphill direction
  std::array<bool, kLegs> foot_contact{};
  std::array<std::array<double, 3>, kLegs> foot_position{};  // m, world
  // The true stability margin: the robot's centre of mass (MuJoCo's subtree COM of the torso)
  // projected along gravity (world -z) against the convex hull of the feet in contact, m;
  // negative outside, -inf with no foot down. What the controller's estimate is judged against.
  std::array<double, 3> com_position{};  // m, world
  double true_margin_m = 0.0;
  bool overturned = false;
  OverturnCause cause = OverturnCause::kNone;
  std::uint64_t steps = 0;     // physics steps since start
};

class SimBackend final : public hw::HardwareInterface {
 public:
  // Checks the options (throws SimError naming the bad one); loads nothing yet.
  SimBackend(const RobotModel& robot, const SimOptions& options);
  ~SimBackend() override;
  SimBackend(const SimBackend&) = delete;
  SimBackend& operator=(const SimBackend&) = delete;

  // Generates the MJCF, loads it and puts the robot standing on the slope, servos holding the
  // standing pose. kFault (with diagnostics) if MuJoCo rejects the model.
  hw::HwResult start() override;
  hw::HwResult read(double now, hw::RobotState& out) override;
  // Goals are clamped to the joint limits and quantised; a non-finite goal rejects the whole
  // command (kBusError, as a corrupt packet on the real bus) and the previous one stays.
  hw::HwResult write(const hw::JointTargets& targets) override;
  void stop() override;  // releases MuJoCo; read/write then return kClosed
  void diagnostics(std::vector<hw::DiagStatus>& out) const override;
  const char* name() const override { return "mujoco-sim"; }

  // Lockstep: advance by period (rounded to physics steps). kClosed before start, kFault on
  // overturn or divergence; in realtime mode it is refused (kFault, diagnostics say why).
  hw::HwResult advance(double period);

  void telemetry(SimTelemetry& out) const;
  SimTelemetry telemetry() const;
  // Offscreen picture of the robot on the incline (EGL surfaceless + Mesa). Throws SimError
  // with the reason (no EGL display, size beyond the model's offscreen buffer, file not written).
  void render_png(const std::string& path, int width, int height) const;

  const SimOptions& options() const { return options_; }
  const std::string& mjcf() const { return mjcf_; }
  double sim_time() const;
  // The loaded world (nullptr before start or after stop): for tests and tools.
  const SimWorld* world() const;

 private:
  struct Impl;
  RobotModel robot_;
  SimOptions options_;
  std::string mjcf_;
  std::string start_error_;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<SimBackend> make_sim_backend(const RobotModel& robot, const SimOptions& options);

}  // namespace hexapod::sim
