#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "hexapod/core/kinematics.hpp"
#include "hexapod/core/units.hpp"
#include "hexapod/service/monitor.hpp"

namespace hexapod::service {

const char* phase_name(std::uint8_t phase) {
  static const char* names[] = {"relaxed", "step1-stand", "step2", "step3", "step4", "hold",
                                "stepping-in", "walking", "stepping-out"};
  return phase < 9 ? names[phase] : "unknown";
}

const char* gait_name(std::uint8_t g) {
  static const char* names[] = {"tripod", "ripple", "wave"};
  return g < 3 ? names[g] : "unknown";
}

const char* controller_name(std::uint8_t c) {
  static const char* names[] = {"none", "linear-small", "linear-large", "fuzzy"};
  return c < 4 ? names[c] : "unknown";
}

void imu_roll_pitch_deg(const sensor_msgs::msg::Imu& imu, double& roll, double& pitch) {
  const auto& o = imu.orientation();
  roll_pitch_deg(o.w(), o.x(), o.y(), o.z(), roll, pitch);
}

void MonitorState::update_rates(double now_s) {
  for (TopicStats* t : {&joint_states, &imu, &joint_commands, &stability, &gait_state, &diagnostics}) {
    t->history.emplace_back(now_s, t->count);
    while (t->history.size() > 2 && t->history[1].first <= now_s - kRateWindowS) t->history.pop_front();
    const auto& [t0, n0] = t->history.front();
    t->rate_hz = now_s > t0 ? static_cast<double>(t->count - n0) / (now_s - t0) : 0.0;
    t->window_count = 0;
  }
}

void MonitorState::update_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& a) {
  std::string prefix = ns;
  if (!prefix.empty() && prefix.front() == '/') prefix.erase(0, 1);
  prefix += '/';
  auto node_of = [](const std::string& name) { return name.substr(0, name.find(": ")); };
  auto ours = [&](const std::string& name) {  // "ns/node[: item]"; "ns/sub/node" is another robot's
    const std::string node = node_of(name);
    return node.compare(0, prefix.size(), prefix) == 0 && node.find('/', prefix.size()) == std::string::npos;
  };
  // An array is a node's whole report: its previous errors go, whether or not repeated.
  for (const auto& d : a.status()) {
    if (!ours(d.name())) continue;
    const std::string node = node_of(d.name());
    for (auto it = diagnostics_latest.begin(); it != diagnostics_latest.end();)
      it = node_of(it->first) == node ? diagnostics_latest.erase(it) : std::next(it);
  }
  for (const auto& d : a.status())
    if (ours(d.name()) && d.level() >= 2) diagnostics_latest[d.name()] = d.message();
  diagnostics_errors.clear();
  for (const auto& [name, message] : diagnostics_latest) diagnostics_errors += name + ": " + message + "; ";
}

nlohmann::json MonitorState::to_json() const {
  nlohmann::json j;
  j["namespace"] = ns;
  j["domain"] = domain;
  for (const TopicStats* t : {&joint_states, &imu, &joint_commands, &stability, &gait_state, &diagnostics})
    j["topics"][t->name] = {{"count", t->count}, {"rate_hz", t->rate_hz}, {"deadline_missed", t->deadline_missed},
                            {"lost", t->lost}, {"rejected", t->rejected}, {"matched", t->matched}};
  if (have_stability) {
    const auto& s = last_stability;
    j["stability"] = {{"margin_m", s.stability_margin()}, {"min_margin_m", min_margin},
                      {"cog_projection_m", {s.cog_projection().x(), s.cog_projection().y()}},
                      {"ideal_cog_m", {s.ideal_cog().x(), s.ideal_cog().y()}}, {"e_m", {s.e_x(), s.e_y()}},
                      {"theta_c_rad", {s.theta_c_x(), s.theta_c_y()}},
                      {"statically_stable", s.statically_stable()}, {"supporting_set", s.supporting_set()}};
  }
  if (have_gait) {
    const auto& g = last_gait;
    j["gait"] = {{"phase", phase_name(g.phase())}, {"gait", gait_name(g.gait())}, {"cycles", g.cycle_count()}, {"controller", controller_name(g.controller())},
                 {"last_command_id", g.last_command_id()}, {"last_command_accepted", g.last_command_accepted()},
                 {"reason", g.reason()}, {"fault", g.fault()}, {"fault_reason", g.fault_reason()}};
  }
  if (have_imu) j["attitude_deg"] = {{"roll", roll_deg}, {"pitch", pitch_deg}};
  j["diagnostics_errors"] = diagnostics_errors;
  return j;
}

std::string MonitorState::render() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "hexapod monitor  /%s  domain %u\n\n", ns.c_str(), domain);
  out += line;
  out += "topic             count      rate Hz  deadline missed  lost  malformed  peers\n";
  for (const TopicStats* t : {&joint_states, &imu, &joint_commands, &stability, &gait_state, &diagnostics}) {
    std::snprintf(line, sizeof line, "%-16s %8llu %11.1f %16llu %5llu %10llu %6d\n", t->name.c_str(),
                  static_cast<unsigned long long>(t->count), t->rate_hz, static_cast<unsigned long long>(t->deadline_missed),
                  static_cast<unsigned long long>(t->lost), static_cast<unsigned long long>(t->rejected), t->matched);
    out += line;
  }
  out += "\n";
  if (have_gait) {
    const auto& g = last_gait;
    std::snprintf(line, sizeof line, "gait      %s %s, %u cycles, controller %s\n", gait_name(g.gait()), phase_name(g.phase()),
                  g.cycle_count(), controller_name(g.controller()));
    out += line;
    std::snprintf(line, sizeof line, "command   #%u %s%s%s\n", g.last_command_id(), g.last_command_accepted() ? "accepted" : "rejected",
                  g.reason().empty() ? "" : ": ", g.reason().c_str());
    out += line;
    std::snprintf(line, sizeof line, "fault     %s\n", g.fault() ? g.fault_reason().c_str() : "none");
    out += line;
  } else {
    out += "gait      (no gait state yet)\n";
  }
  if (have_stability) {
    const auto& s = last_stability;
    std::snprintf(line, sizeof line, "margin    S_m %+.1f mm (min %+.1f mm), %s\n", 1e3 * s.stability_margin(), 1e3 * min_margin,
                  s.statically_stable() ? "statically stable" : "NOT statically stable");
    out += line;
    std::snprintf(line, sizeof line, "COG       projection (%+.1f, %+.1f) mm, ideal (%+.1f, %+.1f) mm, e (%+.1f, %+.1f) mm\n",
                  1e3 * s.cog_projection().x(), 1e3 * s.cog_projection().y(), 1e3 * s.ideal_cog().x(), 1e3 * s.ideal_cog().y(),
                  1e3 * s.e_x(), 1e3 * s.e_y());
    out += line;
    std::snprintf(line, sizeof line, "posture   theta_c (%+.2f, %+.2f) deg\n", rad_to_deg(s.theta_c_x()), rad_to_deg(s.theta_c_y()));
    out += line;
  }
  if (have_imu) {
    std::snprintf(line, sizeof line, "attitude  roll %+.1f deg, pitch %+.1f deg\n", roll_deg, pitch_deg);
    out += line;
  }
  out += "diag      " + (diagnostics_errors.empty() ? std::string("ok") : diagnostics_errors) + "\n";
  return out;
}

}  // namespace hexapod::service
