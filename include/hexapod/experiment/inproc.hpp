// One run of the experiment in a single process: the same policy (supervisor/: the control's
// ControlSupervisor around ControlCore, the gateway's GatewayCore with its watchdog, safety filter
// and fault latch) and MuJoCo SimBackend (lockstep) that hexapod_control and hexapod_gateway
// --backend sim --lockstep run, composed in the order of the gateway's lockstep loop (state ->
// supervisor tick -> gateway cycle: safety, write, one period of physics), without the DDS
// transport between them. The study's modes
// (--max-slope, --gain-sweep, --seeds) run hundreds of runs; process start-up and discovery would
// cost more than the physics. tests/experiment checks it against the DDS path.
#pragma once

#include <array>
#include <atomic>
#include <ostream>
#include <cstdint>
#include <string>
#include <vector>

#include "hexapod/core/gait.hpp"
#include "hexapod/core/model.hpp"
#include "hexapod/core/posture.hpp"
#include "hexapod/servo/config.hpp"
#include "hexapod/sim/world_draw.hpp"
#include "record.hpp"

namespace hexapod {
class GainSchedule;
}

namespace hexapod::experiment {

struct InprocSpec {
  double slope_deg = 0.0;
  double direction_deg = 0.0;     // uphill direction from the heading
  ControllerMode controller = ControllerMode::kNone;
  std::string controller_label;   // as reported (e.g. "linear-small", "linear x4")
  PostureOptions posture;         // law (law_override) and custom gains
  std::uint64_t seed = 1;         // IMU noise and the standing time before WALK
  double duration_s = 20.0;       // simulated; with a task, its time limit
  double task_m = 0.0;            // > 0: the fixed task, walk this far along the heading; the run
                                  // ends when it is done or failed (overturn, a hold of the gait)
  double period_s = 0.02;
  double bus_latency_s = -1.0;    // < 0: one period, as the gateway's sim backend
  servo::ServoControl servo_control;  // robot.yaml's servo_control (the gateway's, with its flags)
  double after_overturn_s = 1.0;
  double max_start_delay_s = 0.5; // WALK after a seeded 0..this standing time
  GaitKind gait = GaitKind::kTripod;
  bool by_velocity = false;       // walk at `twist` instead of the paper's step straight ahead
  BodyTwist twist;
  bool footprints = false;        // record the world position of every foot each period
  sim::WorldDraw world;           // what the physics differ by from the model (nominal: nothing)
  bool guard_only = false;        // the step 2 guard with no controller (ControlCore::set_guard_always)
};

// Where the feet were, each period: the footprints of a walk.
struct FootSample {
  double time_s = 0.0;
  double body_x = 0.0, body_y = 0.0, body_yaw = 0.0;    // m, m, rad: the chest in the world
  std::array<std::array<double, 3>, kLegs> position{};  // m, world
  std::array<bool, kLegs> contact{};
};

// The walk a run commands: the robot description's step, height and period, in the spec's gait.
GaitParams walk_of(const RobotModel& model, GaitKind gait, bool by_velocity, const BodyTwist& twist);
// Metres the body advances per cycle of that walk (0 turning on the spot).
double advance_of(const GaitParams& walk);

struct InprocResult {
  bool ok = false;
  std::string error;
  std::vector<Row> rows;
  RunSummary summary;
  std::vector<FootSample> feet;  // with spec.footprints
  double wall_s = 0.0;
};

// time_s, body_x, body_y, body_yaw_deg, then per leg NAME_x, NAME_y, NAME_z (m, world) and NAME_contact (0/1).
void write_footprints_csv(std::ostream& out, const RobotModel& model, const std::vector<FootSample>& feet);

// Never throws; fuzzy may be null unless the controller is fuzzy.
InprocResult run_inproc(const RobotModel& model, const GainSchedule* fuzzy, const InprocSpec& spec,
                        const std::atomic<bool>& cancel);

}  // namespace hexapod::experiment
