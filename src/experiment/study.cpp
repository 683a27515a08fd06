#include "hexapod/experiment/study.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "hexapod/experiment/stats.hpp"

namespace hexapod::experiment {
namespace {

std::string num(double v, const char* fmt = "%.6f") {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string file_label(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (c == ':' || c == '/' || c == ' ') c = '_';
  return s;
}

// Runs task(i) for i in [0, n) on `jobs` threads.
void parallel_for(std::size_t n, int jobs, const std::atomic<bool>& cancel, const std::function<void(std::size_t)>& task) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n && !cancel.load();) task(i);
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, std::min<int>(jobs, static_cast<int>(n))); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

InprocSpec make_spec(const StudyConfig& c, const ControllerSpec& k, double slope, double direction, std::uint64_t seed) {
  InprocSpec s;
  s.slope_deg = slope;
  s.direction_deg = direction;
  s.controller = k.mode;
  s.controller_label = k.label;
  s.posture = k.posture;
  s.seed = seed;
  s.duration_s = c.duration_s;
  s.task_m = c.task_m;
  s.period_s = c.period_s;
  s.bus_latency_s = c.bus_latency_s;
  s.servo_control = c.servo_control;
  s.max_start_delay_s = c.max_start_delay_s;
  s.gait = k.gait;
  s.by_velocity = c.by_velocity;
  s.twist = c.twist;
  s.footprints = c.footprints;
  s.guard_only = k.guard_only;
  // One world per seed, whatever the controller: the comparisons are paired.
  s.world = c.randomised ? sim::draw_world(c.world_ranges, seed) : sim::nominal_world();
  return s;
}

RunRecord record(const InprocSpec& spec, const InprocResult& r, const StudyConfig& c, const RobotModel& model) {
  RunRecord rec;
  rec.spec = spec;
  rec.summary = r.summary;
  rec.error = r.ok ? "" : r.error;
  const double advance = advance_of(walk_of(model, spec.gait, spec.by_velocity, spec.twist));
  rec.climbed = r.ok && (c.task_m > 0.0 ? task_done(r.summary) : climbed(r.summary, c.min_cycles, c.min_progress, advance));
  rec.wall_s = r.wall_s;
  return rec;
}

}  // namespace

std::string parse_controller_spec(const std::string& text, const PostureOptions& base, ControllerSpec& out) {
  out = ControllerSpec{};
  out.label = text;
  out.posture = base;
  if (text.rfind("linear:", 0) == 0) {
    double g[4];
    char tail = 0;
    if (std::sscanf(text.c_str() + 7, "%lf/%lf/%lf/%lf%c", &g[0], &g[1], &g[2], &g[3], &tail) != 4)
      return "controller '" + text + "': want linear:KPX/KPY/KDX/KDY (four numbers)";
    for (double v : g)
      if (!std::isfinite(v) || v < 0.0) return "controller '" + text + "': gains must be finite and >= 0";
    out.mode = ControllerMode::kLinearCustom;
    out.posture.custom = {g[0], g[1], g[2], g[3]};
    return {};
  }
  if (text == "guard") {
    out.mode = ControllerMode::kNone;
    out.guard_only = true;
    return {};
  }
  if (!parse_controller(text.c_str(), out.mode) || out.mode == ControllerMode::kLinearCustom)
    return "unknown controller '" + text + "' (none, guard, linear-small, linear-large, fuzzy, linear:KPX/KPY/KDX/KDY)";
  return {};
}

bool task_done(const RunSummary& s) { return !s.overturned && !s.held && std::isfinite(s.task_time_s); }

bool climbed(const RunSummary& s, std::uint32_t min_cycles, double min_progress, double advance) {
  return !s.overturned && !s.held && s.cycles >= min_cycles && std::isfinite(s.distance_m) &&
         s.distance_m >= min_progress * advance * static_cast<double>(s.cycles);
}

std::vector<RunRecord> run_grid(const RobotModel& model, const GainSchedule* fuzzy, const std::vector<double>& slopes,
                                const std::vector<double>& directions, const std::vector<ControllerSpec>& controllers,
                                const StudyConfig& c, const std::atomic<bool>& cancel, const RunProgress& progress) {
  std::vector<InprocSpec> specs;
  for (double s : slopes)
    for (double d : directions)
      for (const auto& k : controllers)
        for (std::uint64_t seed : c.seeds) specs.push_back(make_spec(c, k, s, d, seed));
  std::vector<RunRecord> out(specs.size());
  std::mutex m;
  std::size_t done = 0;
  parallel_for(specs.size(), c.jobs, cancel, [&](std::size_t i) {
    InprocResult r = run_inproc(model, fuzzy, specs[i], cancel);
    if (r.ok && c.write_run_csv && c.csv_every > 0) {
      char stem[160];
      std::snprintf(stem, sizeof stem, "/slope%g_dir%g_%s_seed%llu.csv", specs[i].slope_deg, specs[i].direction_deg,
                    file_label(specs[i].controller_label).c_str(), static_cast<unsigned long long>(specs[i].seed));
      std::ofstream csv(c.out_dir + stem);
      std::vector<Row> kept;
      for (std::size_t k = 0; k < r.rows.size(); k += static_cast<std::size_t>(c.csv_every)) kept.push_back(r.rows[k]);
      write_run_csv(csv, kept, model);
    }
    if (r.ok && c.footprints) {
      char stem[160];
      std::snprintf(stem, sizeof stem, "/slope%g_dir%g_%s_seed%llu_feet.csv", specs[i].slope_deg, specs[i].direction_deg,
                    file_label(specs[i].controller_label).c_str(), static_cast<unsigned long long>(specs[i].seed));
      std::ofstream csv(c.out_dir + stem);
      write_footprints_csv(csv, model, r.feet);
    }
    out[i] = record(specs[i], r, c, model);
    std::lock_guard<std::mutex> lock(m);
    progress(++done, specs.size(), out[i]);
  });
  return out;
}

std::vector<MaxSlope> run_max_slope(const RobotModel& model, const GainSchedule* fuzzy,
                                    const std::vector<double>& directions, const std::vector<ControllerSpec>& controllers,
                                    const StudyConfig& c, const std::atomic<bool>& cancel, const RunProgress& progress,
                                    std::vector<RunRecord>& runs) {
  struct Chain {
    std::size_t controller, direction;
    std::uint64_t seed;
    double result = NAN;
    bool censored = false;
  };
  std::vector<Chain> chains;
  for (std::size_t k = 0; k < controllers.size(); ++k)
    for (std::size_t d = 0; d < directions.size(); ++d)
      for (std::uint64_t seed : c.seeds) chains.push_back({k, d, seed});
  // Runs per chain: the upper end, then halvings of [0, hi] down to the resolution.
  const int halvings = static_cast<int>(std::ceil(std::log2(c.max_slope_hi / c.resolution_deg)));
  const std::size_t total = chains.size() * static_cast<std::size_t>(1 + halvings);
  std::mutex m;
  std::size_t done = 0;
  parallel_for(chains.size(), c.jobs, cancel, [&](std::size_t i) {
    Chain& ch = chains[i];
    auto attempt = [&](double slope) {
      const InprocSpec spec = make_spec(c, controllers[ch.controller], slope, directions[ch.direction], ch.seed);
      const RunRecord rec = record(spec, run_inproc(model, fuzzy, spec, cancel), c, model);
      std::lock_guard<std::mutex> lock(m);
      runs.push_back(rec);
      progress(++done, total, rec);
      return rec.climbed;
    };
    double lo = 0.0, hi = c.max_slope_hi;
    if (attempt(hi)) {
      ch.result = hi;
      ch.censored = true;
      return;
    }
    for (int n = 0; n < halvings && !cancel.load(); ++n) {
      const double mid = 0.5 * (lo + hi);
      (attempt(mid) ? lo : hi) = mid;
    }
    ch.result = lo;
  });
  std::vector<MaxSlope> out;
  for (std::size_t k = 0; k < controllers.size(); ++k)
    for (std::size_t d = 0; d < directions.size(); ++d) {
      MaxSlope ms;
      ms.controller = controllers[k].label;
      ms.posture_law = to_string(controllers[k].posture.law);
      ms.direction_deg = directions[d];
      for (const Chain& ch : chains)
        if (ch.controller == k && ch.direction == d) {
          ms.per_seed.push_back(ch.result);
          ms.censored = ms.censored || ch.censored;
        }
      const Estimate e = estimate(ms.per_seed);
      ms.mean = e.mean;
      ms.ci_low = e.ci_low;
      ms.ci_high = e.ci_high;
      out.push_back(ms);
    }
  return out;
}

void write_runs_csv(const std::string& path, const std::vector<RunRecord>& runs) {
  std::ofstream out(path);
  out << kSummaryColumns << ",climbed,error,wall_s," << sim::world_csv_header() << "\n";
  for (const RunRecord& r : runs) {
    RunSummary s = r.summary;
    if (!r.error.empty()) {  // a failed run still says what it was
      s.slope_deg = r.spec.slope_deg;
      s.direction_deg = r.spec.direction_deg;
      s.controller = r.spec.controller_label;
      s.seed = r.spec.seed;
    }
    std::ostringstream line;
    write_summary_line(line, s);
    std::string l = line.str();
    l.pop_back();
    std::string err = r.error;
    for (char& ch : err)
      if (ch == ',' || ch == '\n') ch = ';';
    out << l << ',' << (r.climbed ? 1 : 0) << ',' << err << ',' << num(r.wall_s, "%.3f") << ','
        << sim::world_csv_row(r.spec.world) << '\n';
  }
}

void write_summary_ci_csv(const std::string& path, const std::vector<RunRecord>& runs) {
  using Key = std::tuple<double, double, std::string, std::string>;
  std::map<Key, std::vector<const RunRecord*>> groups;
  std::vector<Key> order;
  for (const RunRecord& r : runs) {
    if (!r.error.empty()) continue;
    const Key k{r.spec.slope_deg, r.spec.direction_deg, r.summary.controller, r.summary.posture_law};
    if (groups.find(k) == groups.end()) order.push_back(k);
    groups[k].push_back(&r);
  }
  struct Metric {
    const char* name;
    double (*get)(const RunRecord&);
  };
  static const Metric metrics[] = {
      {"min_margin_m", [](const RunRecord& r) { return r.summary.min_margin_m; }},
      {"mean_margin_m", [](const RunRecord& r) { return r.summary.mean_margin_m; }},
      {"true_min_margin_m", [](const RunRecord& r) { return r.summary.true_min_margin_m; }},
      {"true_unstable_fraction", [](const RunRecord& r) { return r.summary.true_unstable_fraction; }},
      {"max_tilt_deg", [](const RunRecord& r) { return r.summary.max_tilt_deg; }},
      {"max_imu_x_deg", [](const RunRecord& r) { return r.summary.max_imu_x_deg; }},
      {"distance_per_min_m", [](const RunRecord& r) { return r.summary.distance_per_min_m; }},
      {"step2_wait_s", [](const RunRecord& r) { return r.summary.step2_wait_s; }},
      {"overturned", [](const RunRecord& r) { return r.summary.overturned ? 1.0 : 0.0; }},
      {"climbed", [](const RunRecord& r) { return r.climbed ? 1.0 : 0.0; }},
  };
  std::ofstream out(path);
  out << "slope_deg,direction_deg,controller,posture_law,seeds";
  for (const Metric& m : metrics) out << ',' << m.name << ',' << m.name << "_ci_low," << m.name << "_ci_high";
  out << '\n';
  for (const Key& k : order) {
    const auto& g = groups[k];
    out << num(std::get<0>(k), "%g") << ',' << num(std::get<1>(k), "%g") << ',' << std::get<2>(k) << ',' << std::get<3>(k)
        << ',' << g.size();
    for (const Metric& m : metrics) {
      std::vector<double> xs;
      for (const RunRecord* r : g) xs.push_back(m.get(*r));
      const Estimate e = estimate(xs);
      out << ',' << num(e.mean) << ',' << num(e.ci_low) << ',' << num(e.ci_high);
    }
    out << '\n';
  }
}

void write_max_slope_csv(const std::string& path, const std::vector<MaxSlope>& results) {
  std::ofstream out(path);
  out << "controller,posture_law,direction_deg,max_slope_deg,ci_low_deg,ci_high_deg,seeds\n";
  for (const MaxSlope& r : results)
    out << r.controller << ',' << r.posture_law << ',' << num(r.direction_deg, "%g") << ',' << num(r.mean, "%.2f") << ','
        << num(r.ci_low, "%.2f") << ',' << num(r.ci_high, "%.2f") << ',' << r.per_seed.size() << '\n';
}

}  // namespace hexapod::experiment
