// The hardware gateway service: reads the robot (any HardwareInterface), publishes joint states,
// IMU and diagnostics, and executes joint commands through the last-line safety filter.
//
// The policy (command watchdog, fault latch, safe state, its status) is GatewayCore
// (supervisor/gateway_core.hpp).
// SIGINT/SIGTERM: SAFE first (up to 1 s), then the backend's stop().
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "hexapod/hw/hardware.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/service/options.hpp"
#include "hexapod_msgs/msg/SimTruth.h"

namespace hexapod::service {

struct GatewayOptions {
  CommonOptions common;
  bool lockstep = false;       // advance the backend one period per command (sim): deterministic
  double safe_timeout = 1.0;   // s without commands before the safe state
  std::string safe_state = "stand";  // stand | relax
  std::string at_start = "relax";    // relax | hold: until the first joint command (see above)
  double speed_fraction = 0.8;       // share of servo speed the safety filter allows
  double hold_limit = -1.0;          // s, longest hold before the planned sit; <= 0: the robot description's
  double lockstep_timeout = 2.0;     // s without an answer to a state before a warning (the simulation waits)
  double lockstep_resend = 0.1;      // s without an answer before the state is sent again
  int wait_subscribers = 0;          // before the first state: wait for this many readers of the IMU topic
  // Non-empty: appended to the gateway's /diagnostics message (real hardware without --secure:
  // "anyone on DDS domain N can move this robot").
  std::string insecure_warning;
  // Set for the sim backend: fills ground truth published on sim_truth with every state.
  std::function<void(hexapod_msgs::msg::SimTruth&)> truth;
  // Called once when the loop ends, before the backend stops (e.g. to render the sim).
  std::function<void()> before_stop;
};

class GatewayService {
 public:
  GatewayService(GatewayOptions options, const RobotModel& model, std::unique_ptr<hw::HardwareInterface> hw);
  ~GatewayService();
  int run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::service
