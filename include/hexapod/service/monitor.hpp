// What hexapod_monitor knows about the robot: per-topic arrival statistics and the latest
// values, updated from DDS samples and rendered as a terminal view or one JSON object per line.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "diagnostic_msgs/msg/DiagnosticArray.h"
#include "hexapod_msgs/msg/GaitState.h"
#include "hexapod_msgs/msg/StabilityState.h"
#include "sensor_msgs/msg/Imu.h"

namespace hexapod::service {

struct TopicStats {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t window_count = 0;  // unused by the rate; kept for callers that count both
  double rate_hz = 0.0;             // over the last kRateWindowS (a 1 Hz topic is not 0 Hz between samples)
  std::deque<std::pair<double, std::uint64_t>> history{};  // (s, count) at each view within the window
  std::uint64_t deadline_missed = 0;
  std::uint64_t lost = 0;
  std::uint64_t rejected = 0;  // malformed samples dropped
  int matched = 0;
};

struct MonitorState {
  TopicStats joint_states{"joint_states"}, imu{"imu"}, joint_commands{"joint_commands"},
      stability{"stability"}, gait_state{"gait_state"}, diagnostics{"diagnostics"};
  hexapod_msgs::msg::StabilityState last_stability;
  hexapod_msgs::msg::GaitState last_gait;
  double roll_deg = 0.0, pitch_deg = 0.0;
  bool have_stability = false, have_gait = false, have_imu = false;
  double min_margin = 1e9;
  std::string diagnostics_errors;  // names and messages of this robot's ERROR/STALE statuses, "" if none
  std::map<std::string, std::string> diagnostics_latest;  // this robot's statuses at ERROR/STALE, by name
  std::string ns;
  unsigned domain = 0;

  static constexpr double kRateWindowS = 5.0;
  void update_rates(double now_s);  // now_s: s since the monitor started
  // One array from the shared /diagnostics: statuses of nodes in this robot's namespace ("ns/node"
  // or "ns/node: item") replace their last one; other robots' are ignored.
  void update_diagnostics(const diagnostic_msgs::msg::DiagnosticArray& a);
  nlohmann::json to_json() const;
  std::string render() const;  // the terminal view, ANSI-free lines
};

const char* phase_name(std::uint8_t phase);
const char* controller_name(std::uint8_t controller);
const char* gait_name(std::uint8_t gait);  // GaitCommand GAIT_*
void imu_roll_pitch_deg(const sensor_msgs::msg::Imu& imu, double& roll, double& pitch);

}  // namespace hexapod::service
