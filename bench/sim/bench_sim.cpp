// Speed of the simulated robot at 1 ms physics steps: physics steps per second and the
// real-time factor (simulated seconds per wall-clock second), standing and walking (the
// scripted tripod of tests/sim), through SimBackend's write()/read() as the gateway uses it.
#include <benchmark/benchmark.h>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/sim/sim_backend.hpp"
#include "open_loop_tripod.hpp"
#include "robot.hpp"

namespace {

using namespace hexapod;  // NOLINT: a benchmark's own translation unit

using hexapod::test::robot;

void run(benchmark::State& state, bool walk, double slope_deg, int noslip = sim::SimOptions{}.noslip_iterations) {
  sim::SimOptions o;
  o.noslip_iterations = noslip;
  o.mode = sim::StepMode::kLockstep;
  o.slope_deg = slope_deg;
  sim::SimBackend sim(robot(), o);
  if (sim.start() != hw::HwResult::kOk) {
    state.SkipWithError("SimBackend::start failed");
    return;
  }
  hw::JointTargets targets;
  if (standing_pose(robot(), targets.position) != IkStatus::kOk) {
    state.SkipWithError("no standing pose");
    return;
  }
  hw::RobotState s;
  double t = 0.0;
  for (auto _ : state) {
    // Walking restarts every two cycles so that the robot stays on its feet on any slope.
    if (walk) sim::test::open_loop_tripod(robot(), std::fmod(t, 2 * robot().gait.period), targets.position);
    sim.write(targets);
    benchmark::DoNotOptimize(sim.read(0.0, s));
    t += o.control_period;
  }
  const double sim_seconds = static_cast<double>(state.iterations()) * o.control_period;
  state.counters["real_time_factor"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  state.counters["physics_steps_per_s"] = benchmark::Counter(sim_seconds / o.physics_step, benchmark::Counter::kIsRate);
  state.counters["overturned"] = sim.telemetry().overturned ? 1.0 : 0.0;
}

void BM_SimStandingFlat(benchmark::State& state) { run(state, false, 0.0); }
void BM_SimStanding26deg(benchmark::State& state) { run(state, false, 26.0); }
void BM_SimWalkingFlat(benchmark::State& state) { run(state, true, 0.0); }
void BM_SimWalkingFlatNoSlipOff(benchmark::State& state) { run(state, true, 0.0, 0); }

BENCHMARK(BM_SimStandingFlat)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SimStanding26deg)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SimWalkingFlat)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_SimWalkingFlatNoSlipOff)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
