#include "hexapod/experiment/record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "hexapod/core/gait.hpp"

namespace hexapod::experiment {
namespace {

constexpr auto kPhaseStep2 = static_cast<std::uint8_t>(GaitPhase::kStep2);
constexpr auto kPhaseHold = static_cast<std::uint8_t>(GaitPhase::kHold);
constexpr std::uint8_t kSupportAll = 0;  // StabilityState SUPPORT_ALL: step 2 still waiting

std::string num(double v, const char* fmt = "%.6f") {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

bool is_walking_phase(std::uint8_t phase) { return is_walking(phase); }

void assign_times(std::vector<Row>& rows) {
  const auto first = std::find_if(rows.begin(), rows.end(), [](const Row& r) { return r.has_truth; });
  if (first == rows.end()) {
    // No ground truth at all: time since the first stamp.
    for (auto& r : rows) r.time_s = 1e-9 * static_cast<double>(r.stamp_ns - rows.front().stamp_ns);
    return;
  }
  // Differences of integer stamps: a stamp since 1970 in double seconds keeps only ~0.1 us.
  for (auto& r : rows) r.time_s = first->sim_time + 1e-9 * static_cast<double>(r.stamp_ns - first->stamp_ns);
}

RunSummary summarize(const std::vector<Row>& rows, double slope_deg, const std::string& controller,
                     std::uint32_t final_cycles, const std::string& overturn_cause, double task_m) {
  RunSummary s;
  s.task_m = task_m;
  s.slope_deg = slope_deg;
  s.controller = controller;
  s.cycles = final_cycles;
  s.overturn_cause = overturn_cause;
  double sum = 0.0;
  bool fallen = false, walking = false;
  double t_walk0 = kNaN, t_end = kNaN, prev_t = kNaN;
  std::size_t true_samples = 0, true_below = 0;
  for (const Row& r : rows) {
    const double dt = std::isfinite(prev_t) && std::isfinite(r.time_s) ? r.time_s - prev_t : 0.0;
    prev_t = r.time_s;
    if (r.has_stability && is_walking_phase(r.phase) && !walking) {
      walking = true;
      t_walk0 = r.time_s;
    }
    if (!fallen) t_end = r.time_s;
    if (walking && !fallen && r.has_stability) {
      if (r.phase == kPhaseHold) s.held = true;
      if (r.phase == kPhaseStep2 && r.supporting_set == kSupportAll) s.step2_wait_s += dt;
    }
    if (r.has_imu && std::isfinite(r.imu_x_deg))
      s.max_imu_x_deg = std::isfinite(s.max_imu_x_deg) ? std::max(s.max_imu_x_deg, std::abs(r.imu_x_deg)) : std::abs(r.imu_x_deg);
    ++s.rows;
    if (!r.has_imu) ++s.rows_missing_imu;
    if (!r.has_truth) {
      ++s.rows_missing_truth;
    } else {
      if (r.overturned && !fallen) {
        fallen = true;
        s.overturned = true;
        s.overturn_time_s = r.time_s;
      }
      if (std::isfinite(r.tilt_deg)) s.max_tilt_deg = std::isfinite(s.max_tilt_deg) ? std::max(s.max_tilt_deg, r.tilt_deg) : r.tilt_deg;
      if (std::isfinite(r.distance_m)) s.distance_m = r.distance_m;
      if (walking && !fallen) {
        int down = 0;
        for (bool c : r.contact) down += c ? 1 : 0;
        if (down < 3 || !(r.true_margin_m >= 0.0)) s.outside_s += dt;
        if (task_m > 0.0 && !std::isfinite(s.task_time_s) && r.distance_m >= task_m) s.task_time_s = r.time_s - t_walk0;
      }
    }
    s.cycles = std::max(s.cycles, r.cycle);
    if (fallen || !r.has_stability || !is_walking_phase(r.phase) || r.cycle < 1) continue;
    if (r.has_truth && !std::isnan(r.true_margin_m)) {
      // Every sample with the COM outside the feet in contact counts as unstable. The minimum is
      // taken over settled supports only: at least 3 feet down (else there is no polygon) and the
      // same feet as in the samples before and after, so not the 20 ms instants of the tripod's
      // swap, when the lifting and landing feet make a sliver of a polygon.
      const std::size_t k = static_cast<std::size_t>(&r - rows.data());
      int feet = 0;
      for (bool c : r.contact) feet += c ? 1 : 0;
      const bool settled = k > 0 && k + 1 < rows.size() && rows[k - 1].has_truth && rows[k + 1].has_truth &&
                           rows[k - 1].contact == r.contact && rows[k + 1].contact == r.contact;
      if (feet >= 3 && settled)
        s.true_min_margin_m = std::isnan(s.true_min_margin_m) ? r.true_margin_m : std::min(s.true_min_margin_m, r.true_margin_m);
      s.true_min_margin_all_m =
          std::isnan(s.true_min_margin_all_m) ? r.true_margin_m : std::min(s.true_min_margin_all_m, r.true_margin_m);
      ++true_samples;
      true_below += r.true_margin_m < 0.0 ? 1 : 0;
    }
    if (!std::isfinite(r.margin_m)) continue;
    s.min_margin_m = s.margin_samples == 0 ? r.margin_m : std::min(s.min_margin_m, r.margin_m);
    sum += r.margin_m;
    ++s.margin_samples;
  }
  if (s.margin_samples > 0) s.mean_margin_m = sum / static_cast<double>(s.margin_samples);
  if (true_samples > 0) s.true_unstable_fraction = static_cast<double>(true_below) / static_cast<double>(true_samples);
  if (walking && std::isfinite(t_end) && t_end > t_walk0) {
    s.walk_time_s = t_end - t_walk0;
    if (std::isfinite(s.distance_m)) s.distance_per_min_m = 60.0 * s.distance_m / s.walk_time_s;
  }
  if (std::isfinite(s.distance_m) && s.distance_m >= 0.01) s.outside_s_per_m = s.outside_s / s.distance_m;
  return s;
}

void write_run_csv(std::ostream& out, const std::vector<Row>& rows, const RobotModel& model) {
  out << "time_s,stability_margin_m,cog_proj_x_m,cog_proj_y_m,ideal_cog_x_m,ideal_cog_y_m,e_x_m,e_y_m,"
         "theta_c_x_deg,theta_c_y_deg,imu_x_deg,imu_y_deg,phase,supporting_set,cycle,feet_in_contact";
  for (const auto& leg : model.legs) out << ",contact_" << leg.name;
  out << ",tilt_deg,distance_m,uphill_m,true_margin_m,overturned\n";
  for (const Row& r : rows) {
    if (!r.has_stability) continue;
    int feet = 0;
    for (bool c : r.contact) feet += c ? 1 : 0;
    out << num(r.time_s, "%.3f") << ',' << num(r.margin_m) << ',' << num(r.cog_proj_x) << ',' << num(r.cog_proj_y) << ','
        << num(r.ideal_x) << ',' << num(r.ideal_y) << ',' << num(r.e_x) << ',' << num(r.e_y) << ','
        << num(r.theta_c_x_deg, "%.4f") << ',' << num(r.theta_c_y_deg, "%.4f") << ',' << num(r.imu_x_deg, "%.4f") << ','
        << num(r.imu_y_deg, "%.4f") << ',' << unsigned{r.phase} << ',' << unsigned{r.supporting_set} << ',' << r.cycle << ',';
    if (r.has_truth) out << feet;
    for (bool c : r.contact) out << ',' << (r.has_truth ? (c ? "1" : "0") : "");
    out << ',' << num(r.tilt_deg, "%.4f") << ',' << num(r.distance_m) << ',' << num(r.uphill_m) << ','
        << num(r.true_margin_m) << ',' << (r.has_truth ? (r.overturned ? "1" : "0") : "") << '\n';
  }
}

const char* const kSummaryColumns =
    "slope_deg,direction_deg,controller,posture_law,seed,overturned,held,min_margin_m,mean_margin_m,"
    "true_min_margin_m,true_unstable_fraction,max_tilt_deg,max_imu_x_deg,distance_m,distance_per_min_m,"
    "step2_wait_s,walk_time_s,cycles,true_min_margin_all_m,outside_s,outside_s_per_m,task_m,task_time_s";

void write_summary_header(std::ostream& out) { out << kSummaryColumns << '\n'; }

void write_summary_line(std::ostream& out, const RunSummary& s) {
  out << num(s.slope_deg, "%g") << ',' << num(s.direction_deg, "%g") << ',' << s.controller << ',' << s.posture_law << ','
      << s.seed << ',' << (s.overturned ? 1 : 0) << ',' << (s.held ? 1 : 0) << ',' << num(s.min_margin_m) << ','
      << num(s.mean_margin_m) << ',' << num(s.true_min_margin_m) << ',' << num(s.true_unstable_fraction, "%.4f") << ','
      << num(s.max_tilt_deg, "%.3f") << ',' << num(s.max_imu_x_deg, "%.3f") << ',' << num(s.distance_m, "%.4f") << ','
      << num(s.distance_per_min_m, "%.4f") << ',' << num(s.step2_wait_s, "%.3f") << ',' << num(s.walk_time_s, "%.3f") << ','
      << s.cycles << ',' << num(s.true_min_margin_all_m) << ',' << num(s.outside_s, "%.3f") << ','
      << num(s.outside_s_per_m, "%.3f") << ',' << num(s.task_m, "%g") << ',' << num(s.task_time_s, "%.3f") << '\n';
}

}  // namespace hexapod::experiment
