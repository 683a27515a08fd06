// One control tick for all 18 joints: FK, COG, support polygon, margin, controller, gait, IK.
// Target (issue 2): median at most 5 us on the 2-core CI machine.
#include <benchmark/benchmark.h>

#include "hexapod/core/control_core.hpp"

namespace {

const hexapod::RobotModel& robot() {
  static const hexapod::RobotModel m = hexapod::load_robot_model(std::string(HEXAPOD_CONFIG_DIR) + "/robot.yaml");
  return m;
}

void BM_ControlTick(benchmark::State& state) {
  const auto mode = static_cast<hexapod::ControllerMode>(state.range(0));
  hexapod::ControlCore core(robot(), mode, nullptr);
  core.command(hexapod::GaitCommandType::kStand, {});
  core.command(hexapod::GaitCommandType::kWalk, {0.04, 0.03, 1.6});
  hexapod::JointVector q{}, goal{};
  hexapod::standing_pose(robot(), q);
  hexapod::Stability s;
  double gamma = 0.1;
  for (auto _ : state) {
    core.tick(q, gamma, 0.02, 0.02, goal, s);
    q = goal;
    gamma = -gamma;  // keep the controller working
    benchmark::DoNotOptimize(s.margin);
  }
  state.SetLabel(hexapod::to_string(mode));
}
BENCHMARK(BM_ControlTick)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
