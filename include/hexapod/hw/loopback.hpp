// Loopback backend: commanded positions become measured positions one period later; the IMU
// reports a fixed attitude (level by default). Enough to run the whole DDS loop without a robot.
#pragma once

#include <memory>

#include "hexapod/hw/hardware.hpp"

namespace hexapod::hw {

struct LoopbackOptions {
  double gamma = 0.0;  // rad, fixed IMU roll
  double beta = 0.0;   // rad, fixed IMU pitch
};

std::unique_ptr<HardwareInterface> make_loopback_backend(const RobotModel& model, const LoopbackOptions& options);

}  // namespace hexapod::hw
