#include "hexapod/experiment/run.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include "hexapod/core/gait.hpp"
#include "hexapod/proc/child_process.hpp"
#include "hexapod/core/posture.hpp"
#include "recorder.hpp"

namespace hexapod::experiment {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// GaitCommand_Constants (idl/hexapod_msgs/msg/GaitCommand.idl).
constexpr std::uint8_t kStand = 0, kWalk = 1;
constexpr auto kPhaseHold = static_cast<std::uint8_t>(GaitPhase::kHold);  // GaitState PHASE_HOLD

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::vector<std::string> common_args(const RunConfig& c, const std::string& exe) {
  return {c.bin_dir + "/" + exe, "--qos", c.qos_file, "--profile", c.participant_profile, "--robot", c.robot_file,
          "--namespace", c.ros_namespace, "--period-ms", fmt(c.period_ms), "--log-level", c.log_level};
}

std::string describe_status(int rc) {
  if (rc > 128) return "signal " + std::to_string(rc - 128) + " (" + strsignal(rc - 128) + ")";
  return "exit status " + std::to_string(rc);
}

std::string failure(const proc::ChildProcess& p, const std::string& what) {
  return p.name() + " " + what + " (log " + p.log_path() + "):\n" + p.log_tail();
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kFailed: return "failed";
    case RunStatus::kTimedOut: return "timed out";
    case RunStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::string run_stem(const RunSpec& spec) { return "slope" + fmt(spec.slope_deg) + "_" + spec.controller; }

RunResult run_one(const RunSpec& spec, const RunConfig& c, const RobotModel& model, std::uint32_t domain,
                  const std::atomic<bool>& cancel, const std::function<void(double)>& progress) {
  RunResult res;
  const auto t0 = Clock::now();
  const std::string stem = c.out_dir + "/" + run_stem(spec);
  res.csv_path = stem + ".csv";
  res.png_path = c.render && spec.render ? stem + ".png" : "";
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.run_timeout_s));
  auto timed_out = [&] { return Clock::now() >= deadline; };
  auto finish = [&](RunStatus st, std::string why) {
    res.status = st;
    res.error = std::move(why);
    res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return res;
  };
  ControllerMode mode{};
  if (!parse_controller(spec.controller.c_str(), mode)) return finish(RunStatus::kFailed, "unknown controller " + spec.controller);
  try {
    const std::vector<std::string> env{"ROS_DOMAIN_ID=" + std::to_string(domain)};
    dds::ContextOptions o;
    o.qos_file = c.qos_file;
    o.participant_profile = c.participant_profile;
    o.domain_id = domain;
    o.deadline_scale = c.period_ms / 20.0;
    o.ros_namespace = c.ros_namespace;
    Recorder rec(o);
    // With --mcap, hexapod_record beside the run's own recorder: the gateway then waits for three
    // joint-state subscribers, so the file starts with the run's first period.
    std::optional<proc::ChildProcess> mcap;
    if (c.mcap) {
      res.mcap_path = stem + ".mcap";
      auto record_args = common_args(c, "hexapod_record");
      record_args.insert(record_args.end(), {"--out", res.mcap_path, "--summary", stem + ".mcap.json"});
      mcap.emplace(record_args, env, stem + ".record.log");
    }

    auto control_args = common_args(c, "hexapod_control");
    control_args.insert(control_args.end(), {"--controller", spec.controller, "--lockstep"});
    if (!c.posture_law.empty()) control_args.insert(control_args.end(), {"--posture-law", c.posture_law});
    proc::ChildProcess control(control_args, env, stem + ".control.log");
    // Matched within 15 s, polling so that a control service that dies at start-up is seen at once.
    bool matched = false;
    for (int k = 0; k < 300 && !matched; ++k) {
      if (const auto rc = control.poll()) return finish(RunStatus::kFailed, failure(control, "exited at start-up with " + describe_status(*rc)));
      matched = rec.wait_for_control(milliseconds(50));
    }
    if (!matched) return finish(RunStatus::kTimedOut, failure(control, "did not match the recorder within 15 s"));
    // The walk's lease is renewed every half second of wall time while the run goes on, as an
    // operator's hexapod_cmd does: a runner that dies stops its robot.
    constexpr double lease = 2.0;
    constexpr auto kRenewEvery = milliseconds(500);
    auto next_renewal = std::chrono::steady_clock::now() + kRenewEvery;
    for (std::uint8_t cmd : {kStand, kWalk}) {
      const std::string why = rec.command(cmd, mode, model.gait, milliseconds(10000), cmd == kWalk ? lease : 0.0);
      if (!why.empty()) return finish(RunStatus::kFailed, failure(control, std::string(cmd == kStand ? "STAND" : "WALK") + ": " + why));
    }

    auto gateway_args = common_args(c, "hexapod_gateway");
    gateway_args.insert(gateway_args.end(), {"--backend", "sim", "--lockstep", "--slope-deg", fmt(spec.slope_deg),
                                             "--slope-direction-deg", fmt(c.slope_direction_deg), "--seed",
                                             std::to_string(c.seed), "--duration", fmt(c.duration_s),
                                             "--wait-subscribers", c.mcap ? "3" : "2"});  // control, this recorder (, hexapod_record)
    if (!res.png_path.empty()) gateway_args.insert(gateway_args.end(), {"--render", res.png_path});
    if (c.randomised) gateway_args.insert(gateway_args.end(), {"--world", "randomised"});
    if (c.randomised && !c.world_ranges.empty()) gateway_args.insert(gateway_args.end(), {"--world-ranges", c.world_ranges});
    gateway_args.insert(gateway_args.end(), c.gateway_args.begin(), c.gateway_args.end());
    proc::ChildProcess gateway(gateway_args, env, stem + ".gateway.log");

    // Start-up: the gateway's first joint state goes out before discovery has matched every
    // endpoint, so the control service can see a joint state without its IMU sample, report
    // "IMU missed its deadline" and hold the stance (it resumes only on a new command). Once the
    // gateway is stepping and the fault has cleared, STAND and WALK are sent again; the periods
    // before that are start-up transient, outside the margin window.
    bool armed = false;
    double overturn_at = -1.0;
    bool stopped_early = false;
    while (true) {
      if (const auto rc = gateway.poll()) {
        if (*rc != 0) return finish(RunStatus::kFailed, failure(gateway, "exited with " + describe_status(*rc)));
        break;
      }
      if (const auto rc = control.poll())
        return finish(RunStatus::kFailed, failure(control, "exited during the run with " + describe_status(*rc)));
      if (cancel.load()) {
        gateway.terminate(milliseconds(5000));
        control.terminate(milliseconds(3000));
        return finish(RunStatus::kCancelled, "cancelled");
      }
      if (timed_out())
        return finish(RunStatus::kTimedOut, failure(gateway, "run did not finish within " + fmt(c.run_timeout_s) + " s wall time"));
      const double t = rec.sim_time();
      progress(t);
      if (!armed && rec.truth_samples() >= 5) {
        std::uint8_t phase = 0;
        rec.gait_fault(nullptr, &phase);
        if (phase != kPhaseHold) {
          armed = true;  // walking from the first period
        } else if (rec.command(kStand, mode, model.gait, milliseconds(10000)).empty()) {
          // Accepted once the sensor fault has cleared; refused before, and tried again next time.
          const std::string err = rec.command(kWalk, mode, model.gait, milliseconds(10000), lease);
          if (!err.empty()) return finish(RunStatus::kFailed, failure(control, "restarting the walk after start-up: " + err));
          res.restarted_at_s = rec.sim_time();
          armed = true;
        }
      }
      if (std::chrono::steady_clock::now() >= next_renewal) {
        rec.renew(lease);
        next_renewal += kRenewEvery;
      }
      // An overturn ends the run: record a little of the fall (Figs. 24 and 26), then stop.
      if (rec.overturned() && overturn_at < 0.0) overturn_at = t;
      if (!stopped_early && overturn_at >= 0.0 && t >= overturn_at + c.after_overturn_s) {
        stopped_early = true;
        const int rc = gateway.terminate(milliseconds(10000));
        if (rc != 0) return finish(RunStatus::kFailed, failure(gateway, "did not stop cleanly on SIGTERM (status " + std::to_string(rc) + ")"));
        break;
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    std::this_thread::sleep_for(milliseconds(200));  // the last samples in flight
    if (const int rc = control.terminate(milliseconds(5000)); rc != 0)
      return finish(RunStatus::kFailed, failure(control, "did not stop cleanly on SIGTERM (status " + std::to_string(rc) + ")"));
    if (mcap) {
      if (const int rc = mcap->terminate(milliseconds(5000)); rc != 0)
        return finish(RunStatus::kFailed, failure(*mcap, "did not write its file (status " + std::to_string(rc) + ")"));
    }

    std::vector<Row> rows = rec.rows();
    if (rows.empty() || rec.truth_samples() == 0)
      return finish(RunStatus::kFailed, failure(gateway, "published nothing the recorder received"));
    assign_times(rows);
    std::ofstream csv(res.csv_path);
    write_run_csv(csv, rows, model);
    if (!csv) return finish(RunStatus::kFailed, "cannot write " + res.csv_path);
    res.summary = summarize(rows, spec.slope_deg, spec.controller, rec.cycles(), rec.overturn_cause(), c.task_m);
    res.summary.direction_deg = c.slope_direction_deg;
    res.summary.seed = c.seed;
    res.summary.posture_law = c.posture_law.empty() ? to_string(model.compensation.law) : c.posture_law;
    res.sim_s = rows.back().time_s;
    return finish(RunStatus::kOk, "");
  } catch (const std::exception& e) {
    return finish(RunStatus::kFailed, e.what());
  }
}

}  // namespace hexapod::experiment
