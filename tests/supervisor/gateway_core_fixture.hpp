// GatewayCore over the fault-injecting double around the loopback backend, one cycle at a time:
// the fixture of tests/supervisor's gateway tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "faulty_hardware.hpp"
#include "hexapod/hw/loopback.hpp"
#include "hexapod/supervisor/gateway_core.hpp"
#include "robot.hpp"

namespace hexapod::supervisor {

using hw::HwResult;
constexpr double T = 0.02;

inline const RobotModel& model() { return hexapod::test::robot(); }

class GatewayCoreTest : public ::testing::Test {
 protected:
  explicit GatewayCoreTest(GatewayPolicy p = {}) : fake_(hw::make_loopback_backend(model(), {})), policy_(p) {}
  GatewayCore& core() {
    if (!core_) {
      core_ = std::make_unique<GatewayCore>(model(), fake_, policy_);
      EXPECT_EQ(core_->start(state_), HwResult::kOk);
      start_ = state_.position;
    }
    return *core_;
  }
  // Runs n cycles from the current time; a command of `goal` in each when given.
  GatewayCore::Cycle run(int n, const JointVector* goal = nullptr) {
    GatewayCore::Cycle c;
    for (int k = 0; k < n; ++k, t_ += T) {
      if (goal != nullptr) core().command(*goal, t_);
      c = core().cycle(t_, t_, state_);
    }
    return c;
  }
  static double max_diff(const JointVector& a, const JointVector& b) {
    double d = 0.0;
    for (std::size_t k = 0; k < kJoints; ++k) d = std::max(d, std::abs(a[k] - b[k]));
    return d;
  }
  JointVector moved_goal() {  // the start pose with one femur raised 0.3 rad
    core();
    JointVector g = start_;
    g[1] += 0.3;
    return g;
  }

  test::FaultyHardware fake_;
  GatewayPolicy policy_;
  std::unique_ptr<GatewayCore> core_;
  hw::RobotState state_;
  JointVector start_{};
  double t_ = 0.0;
};

}  // namespace hexapod::supervisor
