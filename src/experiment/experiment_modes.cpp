#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment_cli.hpp"
#include "hexapod/core/paths.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/proc/child_process.hpp"
#include "hexapod/proc/domain_lease.hpp"
#include "hexapod/service/fuzzy_schedule.hpp"
#include "hexapod/service/options.hpp"
#include "hexapod/sim/world_draw.hpp"
#include "progress.hpp"

// hexapod_experiment's two modes: the in-process study (study.hpp) and the runs of the real
// processes over DDS (run.hpp), and the plot script after either.
namespace hexapod::experiment {
namespace {

namespace fs = std::filesystem;
using namespace service::exit_codes;

std::string outcome(const RunResult& r) {
  char buf[256];
  if (r.status != RunStatus::kOk) return std::string(to_string(r.status)) + " after " + std::to_string(static_cast<int>(r.wall_s)) + " s";
  const auto& s = r.summary;
  if (s.overturned)
    std::snprintf(buf, sizeof buf, "OVERTURNED at %.1f s (%s), min margin %.1f mm, %u cycles, %.1f s wall", s.overturn_time_s,
                  s.overturn_cause.c_str(), 1e3 * s.min_margin_m, s.cycles, r.wall_s);
  else
    std::snprintf(buf, sizeof buf, "walked %.3f m in %u cycles, min margin %.1f mm, max tilt %.1f deg, %.1f s wall",
                  s.distance_m, s.cycles, 1e3 * s.min_margin_m, s.max_tilt_deg, r.wall_s);
  return buf;
}

// The controllers to run: --controllers, then the --gain-sweep ones, each in every gait.
std::string controller_specs(const Cli& c, const PostureOptions& base, std::vector<ControllerSpec>& specs) {
  for (const auto& k : c.controllers) {
    ControllerSpec spec;
    if (std::string why = parse_controller_spec(k, base, spec); !why.empty()) return why;
    specs.push_back(spec);
  }
  for (double f : c.gain_sweep) {
    const PdGains& g = kLinearSmallGains;
    char text[96];
    std::snprintf(text, sizeof text, "linear:%g/%g/%g/%g", f * g.K_p_x, f * g.K_p_y, f * g.K_d_x, f * g.K_d_y);
    ControllerSpec spec;
    parse_controller_spec(text, base, spec);
    specs.push_back(spec);
  }
  std::vector<ControllerSpec> all;
  for (const std::string& g : c.gaits)
    for (auto spec : specs) {
      spec.gait = g == "ripple" ? GaitKind::kRipple : g == "wave" ? GaitKind::kWave : GaitKind::kTripod;
      if (spec.gait != GaitKind::kTripod) spec.label += " " + g;
      all.push_back(spec);
    }
  specs = all;
  return {};
}

// The study's configuration from the options; throws on a bad servo override or world ranges file.
void configure_study(Cli& c) {
  StudyConfig& s = c.study;
  s.by_velocity = c.by_velocity;
  s.twist = {c.vx, c.vy, c.yaw_rate};
  s.out_dir = c.run.out_dir;
  s.jobs = c.jobs;
  s.duration_s = c.run.duration_s;
  s.period_s = 1e-3 * c.run.period_ms;
  s.bus_latency_s = c.sim_flags.bus_latency;
  s.servo_control = service::servo_control(c.run.robot_file, c.servo_flags);
  s.seeds.clear();
  for (int k = 0; k < c.seeds; ++k) s.seeds.push_back(c.first_seed + static_cast<std::uint64_t>(k));
  s.randomised = c.world == "randomised";
  if (s.randomised)
    s.world_ranges = sim::load_world_ranges(c.world_ranges_file.empty() ? data_path("config/world_ranges.yaml") : c.world_ranges_file);
}

// One line per run finished: its place, the time so far and left, and how it ended.
void progress_line(const Cli& c, std::chrono::steady_clock::time_point t0, std::size_t done, std::size_t total,
                   const RunRecord& r) {
  const auto& s = r.summary;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double eta = done > 0 ? el * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  if (!r.error.empty()) {
    std::fprintf(stderr, "[%zu/%zu %.0f s, about %.0f s left] %g deg dir %g %s seed %llu: FAILED: %s\n", done, total, el, eta,
                 r.spec.slope_deg, r.spec.direction_deg, r.spec.controller_label.c_str(),
                 static_cast<unsigned long long>(r.spec.seed), r.error.c_str());
    return;
  }
  const char* how = s.overturned ? "OVERTURNED" : s.held ? "held (fault)" : r.climbed ? "climbed"
                    : c.study.task_m > 0.0 ? "task not done in time" : "too few cycles";
  std::fprintf(stderr, "[%zu/%zu %.0f s, about %.0f s left] %g deg dir %g %s seed %llu: %s, %u cycles, true min margin %.1f mm, %.2f s wall\n",
               done, total, el, eta, r.spec.slope_deg, r.spec.direction_deg, r.spec.controller_label.c_str(),
               static_cast<unsigned long long>(r.spec.seed), how, s.cycles, 1e3 * s.true_min_margin_m, r.wall_s);
}

// DIR/experiment.json of a study: what ran, with which settings, in how long.
void write_study_meta(const Cli& c, const RobotModel& model, const PostureOptions& base, std::size_t runs, double wall) {
  nlohmann::json meta;
  meta["engine"] = "inproc";
  meta["mode"] = c.max_slope ? "max_slope" : "grid";
  meta["gaits"] = c.gaits;
  meta["periodic_target"] = model.gait.periodic_target == PeriodicTarget::kStance ? "stance" : "support";
  if (c.by_velocity) meta["twist"] = {{"vx_m_s", c.vx}, {"vy_m_s", c.vy}, {"yaw_rate_rad_s", c.yaw_rate}};
  meta["command"] = c.command;
  meta["seeds"] = c.seeds;
  meta["first_seed"] = c.first_seed;
  meta["world"] = c.world;
  if (c.study.randomised)
    meta["world_ranges"] = c.world_ranges_file.empty() ? data_path("config/world_ranges.yaml") : c.world_ranges_file;
  meta["duration_s"] = c.run.duration_s;
  meta["period_ms"] = c.run.period_ms;
  meta["bus_latency_ms"] = c.sim_flags.bus_latency < 0.0 ? c.run.period_ms : 1e3 * c.sim_flags.bus_latency;
  const auto& t28 = c.study.servo_control.rx28.table;
  meta["servo"] = {{"compliance_margin", t28.cw_compliance_margin}, {"compliance_slope", t28.cw_compliance_slope},
                   {"punch", t28.punch}, {"torque_limit", t28.torque_limit}, {"backlash_deg", c.study.servo_control.rx28.backlash_deg}};
  meta["task_m"] = c.study.task_m;
  meta["min_cycles"] = c.study.min_cycles;
  meta["min_progress"] = c.study.min_progress;
  meta["resolution_deg"] = c.study.max_slope_hi / std::pow(2.0, std::ceil(std::log2(c.study.max_slope_hi / c.study.resolution_deg)));
  meta["posture_law"] = to_string(base.law);
  meta["compensation_mode"] = model.compensation.mode == CompensationMode::kBodyShift ? "body_shift" : "leg_angles";
  meta["stance_height_m"] = model.gait.stance_height;
  meta["robot_file"] = c.run.robot_file;
  meta["runs"] = runs;
  meta["wall_s"] = wall;
  std::ofstream(c.run.out_dir + "/experiment.json") << meta.dump(2) << '\n';
}

}  // namespace

int run_inproc_mode(Cli& c, RobotModel& model) {
  if (c.stance_height > 0.0) model.gait.stance_height = c.stance_height;
  if (!c.periodic_target.empty())
    model.gait.periodic_target = c.periodic_target == "stance" ? PeriodicTarget::kStance : PeriodicTarget::kSupport;
  if (!c.compensation.empty())
    model.compensation.mode = c.compensation == "leg_angles" ? CompensationMode::kLegAngles : CompensationMode::kBodyShift;
  PostureOptions base;
  base.law_override = true;
  base.law = model.compensation.law;
  if (!c.law.empty()) parse_posture_law(c.law.c_str(), base.law);
  std::vector<ControllerSpec> specs;
  if (const std::string why = controller_specs(c, base, specs); !why.empty()) {
    std::fprintf(stderr, "hexapod_experiment: %s\n", why.c_str());
    return kExitUsage;
  }
  std::unique_ptr<GainSchedule> fuzzy;
  try {
    validate(model);
    configure_study(c);
    fuzzy = service::load_fuzzy_schedule(c.fuzzy_file.empty() ? data_path("config/fuzzy_pd.fll") : c.fuzzy_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
    return kExitConfig;
  }
  std::atomic<bool> cancel{false};
  dds::SignalWatcher signals([&](int) { cancel = true; });
  const auto t0 = std::chrono::steady_clock::now();
  auto line = [&](std::size_t done, std::size_t total, const RunRecord& r) { progress_line(c, t0, done, total, r); };
  std::vector<RunRecord> runs;
  if (c.max_slope) {
    const auto results = run_max_slope(model, fuzzy.get(), c.directions, specs, c.study, cancel, line, runs);
    write_max_slope_csv(c.run.out_dir + "/max_slope.csv", results);
    for (const auto& r : results)
      std::fprintf(stderr, "max slope %s (%s) dir %g: %.1f deg [%.1f, %.1f]%s\n", r.controller.c_str(), r.posture_law.c_str(),
                   r.direction_deg, r.mean, r.ci_low, r.ci_high, r.censored ? " (some seed climbed the upper end)" : "");
  } else {
    runs = run_grid(model, fuzzy.get(), c.slopes, c.directions, specs, c.study, cancel, line);
  }
  write_runs_csv(c.run.out_dir + "/runs.csv", runs);
  if (!c.max_slope) write_summary_ci_csv(c.run.out_dir + "/summary_ci.csv", runs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_study_meta(c, model, base, runs.size(), wall);
  std::size_t failed = 0;
  for (const auto& r : runs) failed += r.error.empty() ? 0 : 1;
  std::fprintf(stderr, "%zu runs (%zu failed) in %.1f s wall; %s/%s\n", runs.size(), failed, wall, c.run.out_dir.c_str(),
               c.max_slope ? "max_slope.csv" : "summary_ci.csv");
  if (cancel.load()) return kExitInterrupted;
  return run_plots(c, failed > 0 ? kExitFailure : kExitOk);
}

int run_dds_mode(Cli& c, const RobotModel& model) {
  std::vector<RunSpec> specs;
  // One picture per slope, of the last controller listed (by default fuzzy): rendering costs
  // about 1.5 s a run; --render-all pictures every run.
  for (double s : c.slopes)
    for (const auto& k : c.controllers) specs.push_back({s, k, c.render_all || k == c.controllers.back()});
  // Without --domain every run leases a domain no other leasing process (a test, another runner)
  // uses; with it, run k uses domain + k.
  std::vector<std::uint32_t> domains(specs.size());
  std::vector<hexapod::proc::DomainLease> leases;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (c.domain >= 0) {
      domains[k] = static_cast<std::uint32_t>((static_cast<std::size_t>(c.domain) + k) % (hexapod::dds::kMaxDomainId + 1));
    } else {
      leases.emplace_back(1, 100);
      domains[k] = leases.back().id();
    }
  }
  auto domain_of = [&](std::size_t k) { return domains[k]; };

  std::atomic<bool> cancel{false};
  hexapod::dds::SignalWatcher signals([&](int) { cancel = true; });
  // No real-time priority here or in the services: lockstep runs are paced by their messages. With
  // the services at SCHED_FIFO and the recorders at SCHED_OTHER, a loaded machine starved the
  // recorders (up to 45 % of a run's rows lost beside two busy loops); with the recorders at 48,
  // two runs at once kept both cores busy at 48-50 and one recorder got nothing (ctest -j2).
  Progress progress(stderr, specs.size(), c.run.duration_s);
  std::vector<RunResult> results(specs.size());
  std::atomic<std::size_t> next{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t k; (k = next++) < specs.size() && !cancel.load();) {
      char label[96];
      std::snprintf(label, sizeof label, "%g deg, %s", specs[k].slope_deg, specs[k].controller.c_str());
      progress.started(k, label);
      results[k] = run_one(specs[k], c.run, model, domain_of(k), cancel, [&](double t) { progress.advanced(t); });
      progress.finished(k, label, outcome(results[k]));
      if (results[k].status != RunStatus::kOk && results[k].status != RunStatus::kCancelled)
        std::fprintf(stderr, "  %s\n", results[k].error.c_str());
    }
  };
  std::vector<std::thread> workers;
  for (int j = 0; j < std::min<int>(c.jobs, static_cast<int>(specs.size())); ++j) workers.emplace_back(worker);
  for (auto& w : workers) w.join();
  progress.done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // summary.csv and the run metadata the report script reads.
  int rc = kExitOk;
  double sim_total = 0.0;
  {
    std::ofstream sum(c.run.out_dir + "/summary.csv");
    write_summary_header(sum);
    nlohmann::json meta;
    meta["command"] = c.command;
    meta["duration_s"] = c.run.duration_s;
    meta["period_ms"] = c.run.period_ms;
    meta["seed"] = c.run.seed;
    meta["world"] = c.run.randomised ? "randomised" : "nominal";  // randomised: the world of the seed
    meta["task_m"] = c.run.task_m;
    meta["slope_direction_deg"] = c.run.slope_direction_deg;
    meta["after_overturn_s"] = c.run.after_overturn_s;
    meta["jobs"] = c.jobs;
    meta["robot_file"] = c.run.robot_file;
    meta["gait"] = {{"stance_height_m", model.gait.stance_height}, {"stance_radius_m", model.gait.stance_radius},
                    {"step_length_m", model.gait.step_length}, {"step_height_m", model.gait.step_height},
                    {"period_s", model.gait.period}, {"epsilon_m", model.gait.epsilon}};
    meta["margin_window"] = "walking phases (STEP_2..STEP_4) after the first complete gait cycle, up to the overturn";
    for (std::size_t k = 0; k < specs.size(); ++k) {
      const auto& r = results[k];
      if (r.status == RunStatus::kOk) write_summary_line(sum, r.summary);
      sim_total += r.sim_s;
      nlohmann::json j{{"slope_deg", specs[k].slope_deg}, {"controller", specs[k].controller}, {"status", to_string(r.status)},
                       {"wall_s", r.wall_s}, {"sim_s", r.sim_s}, {"csv", fs::path(r.csv_path).filename().string()},
                       {"png", r.png_path.empty() ? "" : fs::path(r.png_path).filename().string()},
                       {"domain", domain_of(k)}};
      if (r.status == RunStatus::kOk) {
        j["overturned"] = r.summary.overturned;
        j["overturn_time_s"] = std::isfinite(r.summary.overturn_time_s) ? nlohmann::json(r.summary.overturn_time_s) : nlohmann::json();
        j["overturn_cause"] = r.summary.overturn_cause;
        j["margin_samples"] = r.summary.margin_samples;
        j["walk_restarted_at_s"] = r.restarted_at_s >= 0.0 ? nlohmann::json(r.restarted_at_s) : nlohmann::json();
        j["rows"] = r.summary.rows;
        j["rows_missing_imu"] = r.summary.rows_missing_imu;
        j["rows_missing_truth"] = r.summary.rows_missing_truth;
      } else {
        j["error"] = r.error;
      }
      meta["runs"].push_back(j);
      if (r.status == RunStatus::kCancelled) rc = std::max<int>(rc, kExitInterrupted);
      else if (r.status == RunStatus::kTimedOut && rc != kExitInterrupted) rc = kExitTimeout;
      else if (r.status == RunStatus::kFailed && rc == kExitOk) rc = kExitFailure;
    }
    if (cancel.load()) rc = kExitInterrupted;
    std::vector<hexapod::experiment::RunRecord> records;
    for (std::size_t k = 0; k < specs.size(); ++k)
      if (results[k].status == RunStatus::kOk) {
        hexapod::experiment::RunRecord r;
        r.spec.slope_deg = specs[k].slope_deg;
        r.spec.direction_deg = c.run.slope_direction_deg;
        r.spec.controller_label = specs[k].controller;
        r.spec.seed = c.run.seed;
        r.summary = results[k].summary;
        r.climbed = hexapod::experiment::climbed(r.summary, c.study.min_cycles, c.study.min_progress,
                                                 1.5 * model.gait.step_length);  // the DDS engine walks the paper's tripod
        records.push_back(r);
      }
    hexapod::experiment::write_summary_ci_csv(c.run.out_dir + "/summary_ci.csv", records);
    meta["engine"] = "dds";
    meta["wall_s"] = wall;
    meta["sim_s_total"] = sim_total;
    std::ofstream(c.run.out_dir + "/experiment.json") << meta.dump(2) << '\n';
    if (!sum) {
      std::fprintf(stderr, "hexapod_experiment: cannot write %s/summary.csv\n", c.run.out_dir.c_str());
      return kExitFailure;
    }
  }
  std::fprintf(stderr, "%zu runs, %.1f s simulated in %.1f s wall (%.1fx real time); summary: %s/summary.csv\n",
               specs.size(), sim_total, wall, wall > 0 ? sim_total / wall : 0.0, c.run.out_dir.c_str());

  return cancel.load() ? rc : run_plots(c, rc);
}

int run_plots(const Cli& c, int rc) {
  if (c.no_plots) return rc;
  try {
    proc::ChildProcess plot({c.python, c.plot_script, c.run.out_dir}, {}, c.run.out_dir + "/plot.log");
    const auto prc = plot.wait(std::chrono::minutes(5));
    if (!prc || *prc != 0) {
      std::fprintf(stderr, "hexapod_experiment: %s failed (log %s):\n%s", c.plot_script.c_str(), plot.log_path().c_str(),
                   plot.log_tail(12).c_str());
      if (!prc) plot.terminate(std::chrono::milliseconds(1000));
      return rc == kExitOk ? kExitFailure : rc;
    }
    std::fprintf(stderr, "report: %s/report.md\n", c.run.out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_experiment: %s\n", e.what());
    return rc == kExitOk ? kExitFailure : rc;
  }
  return rc;
}

}  // namespace hexapod::experiment
