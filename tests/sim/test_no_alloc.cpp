// The gateway's tick calls write() and read(): neither allocates once the backend is running
// (MuJoCo steps on its preallocated stack; the servo queue and IMU are fixed-size).
#include "alloc_counter.hpp"
#include "open_loop_tripod.hpp"
#include "sim_test_util.hpp"

namespace hexapod::sim::test {
namespace {

TEST(SimNoAlloc, WriteAndReadDoNotAllocate) {
  for (StepMode mode : {StepMode::kLockstep, StepMode::kRealtime}) {
    SimOptions o = lockstep(10.0);
    o.mode = mode;
    SimBackend sim(robot(), o);
    ASSERT_EQ(sim.start(), hw::HwResult::kOk);
    hw::RobotState s;
    JointVector q{};
    hw::JointTargets t;
    sim.read(0.0, s);  // realtime: fixes the epoch
    SimTelemetry telemetry;
    hexapod::test::alloc_counting(true);
    for (int i = 0; i < 200; ++i) {
      open_loop_tripod(robot(), i * o.control_period, q);
      t.position = q;
      sim.write(t);
      sim.read((i + 1) * o.control_period, s);
      sim.telemetry(telemetry);
    }
    hexapod::test::alloc_counting(false);
    EXPECT_EQ(hexapod::test::allocations(), 0u) << (mode == StepMode::kLockstep ? "lockstep" : "realtime");
    EXPECT_NEAR(sim.sim_time(), 2.0, 1e-9);
  }
}

}  // namespace
}  // namespace hexapod::sim::test
