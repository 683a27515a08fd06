// One run of the experiment: hexapod_control and hexapod_gateway (--backend sim --lockstep) as
// real processes on a DDS domain of their own, driven and recorded by a Recorder.
//
// Order matters in lockstep: the gateway steps as soon as a control service answers its first
// joint state, so control starts first, receives STAND and WALK (it accepts both before any joint
// state), the recorder matches its writers, and only then the gateway starts.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hexapod/core/model.hpp"
#include "record.hpp"

namespace hexapod::experiment {

struct RunSpec {
  double slope_deg = 0.0;
  std::string controller;  // none | linear-small | linear-large | fuzzy
  bool render = true;      // a picture of this run (about 1.5 s of wall time)
};

struct RunConfig {
  std::string bin_dir;         // where hexapod_gateway and hexapod_control are
  std::string out_dir;         // per-run CSV, PNG and logs go here
  std::string qos_file;
  std::string participant_profile = "hexapod_participant_loopback";
  std::string robot_file;
  std::string ros_namespace = "hexapod";
  double duration_s = 20.0;    // simulated seconds
  double period_ms = 20.0;
  double after_overturn_s = 1.0;  // simulated seconds recorded after the overturn latches
  double slope_direction_deg = 0.0;
  std::uint32_t seed = 1;
  double run_timeout_s = 120.0;  // wall-clock limit of one run
  bool render = true;
  std::string log_level = "warn";
  std::string posture_law;     // hexapod_control --posture-law; empty: the robot description's
  std::vector<std::string> gateway_args;  // more hexapod_gateway options (servo control-table overrides)
  bool mcap = false;           // also record every topic of each run with hexapod_record (<stem>.mcap)
  bool randomised = false;     // hexapod_gateway --world randomised: the world of `seed` (sim/world_draw.hpp)
  std::string world_ranges;    // its ranges; empty: config/world_ranges.yaml
  double task_m = 0.0;         // > 0: the summary's fixed task (RunSummary::task_time_s)
};

enum class RunStatus { kOk, kFailed, kTimedOut, kCancelled };
const char* to_string(RunStatus s);

struct RunResult {
  RunStatus status = RunStatus::kFailed;
  std::string error;  // what failed, with the log tail of the process concerned
  RunSummary summary;
  double wall_s = 0.0;
  double sim_s = 0.0;  // simulated seconds recorded
  double restarted_at_s = -1.0;  // simulated time STAND/WALK were re-sent after a start-up hold, or -1
  std::string csv_path, png_path;
  std::string mcap_path;  // with RunConfig::mcap
};

// File stem of a run: "slope22_fuzzy".
std::string run_stem(const RunSpec& spec);

// Runs one combination on `domain`. progress(sim_time) is called from this thread while it runs.
// Never throws: failures come back in RunResult.
RunResult run_one(const RunSpec& spec, const RunConfig& config, const RobotModel& model, std::uint32_t domain,
                  const std::atomic<bool>& cancel, const std::function<void(double)>& progress);

}  // namespace hexapod::experiment
