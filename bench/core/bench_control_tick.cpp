// One control tick for all 18 joints (FK, COG, support polygon, margin, controller, gait, IK) with
// each controller, fuzzy included, beside a reference measured in the same run: one forward plus
// inverse kinematics of all six legs. The tick's cost as a ratio to the reference compares across
// machines, which the absolute figure does not.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include "hexapod/core/control_core.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/service/fuzzy_schedule.hpp"
#include "robot.hpp"

namespace {

using hexapod::test::robot;

const hexapod::GainSchedule* fuzzy() {
  static const std::unique_ptr<hexapod::GainSchedule> s = hexapod::service::load_fuzzy_schedule(HEXAPOD_DEFAULT_FUZZY_FILE);
  return s.get();
}

void BM_ControlTick(benchmark::State& state) {
  const auto mode = static_cast<hexapod::ControllerMode>(state.range(0));
  hexapod::ControlCore core(robot(), mode, mode == hexapod::ControllerMode::kFuzzy ? fuzzy() : nullptr);
  core.command(hexapod::GaitCommandType::kStand, {});
  core.command(hexapod::GaitCommandType::kWalk, {0.04, 0.03, 1.6});
  hexapod::JointVector q{}, goal{};
  hexapod::standing_pose(robot(), q);
  hexapod::Stability s;
  // A steady 10 deg roll: the gait walks through its steps and the controller works against it
  // (a roll flipping sign every tick kept the epsilon guard of step 1 waiting: controlled 0.3 %).
  const double gamma = 0.1745;
  std::int64_t controlled = 0;
  for (auto _ : state) {
    core.tick(q, gamma, 0.02, 0.02, goal, s);
    q = goal;
    controlled += s.delta_theta.squaredNorm() > 0.0 ? 1 : 0;
    benchmark::DoNotOptimize(s.margin);
  }
  // The share of ticks in which the posture controller ran (the others are swing-free phases).
  state.counters["controlled"] = benchmark::Counter(static_cast<double>(controlled), benchmark::Counter::kAvgIterations);
  state.SetLabel(hexapod::to_string(mode));
}
BENCHMARK(BM_ControlTick)->Arg(0)->Arg(1)->Arg(3)->Repetitions(5)->ReportAggregatesOnly(true);

// The reference: every leg's foot from its joints (FK) and the joints back from the foot (IK).
void BM_ReferenceFkIk18(benchmark::State& state) {
  hexapod::JointVector q{};
  hexapod::standing_pose(robot(), q);
  for (auto _ : state) {
    for (std::size_t leg = 0; leg < hexapod::kLegs; ++leg) {
      const auto& spec = robot().legs[leg];
      const hexapod::Vec3 p = hexapod::foot_position(spec, hexapod::leg_angles(q, leg));
      hexapod::LegAngles out{};
      benchmark::DoNotOptimize(hexapod::leg_inverse(spec, p, out));
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetLabel("fk+ik, 18 joints");
}
BENCHMARK(BM_ReferenceFkIk18)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
