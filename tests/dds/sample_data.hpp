// Deterministic samples of every topic type, shared by the test publisher and the tests: sample i
// carries i in header.stamp.sec (kBaseSec + i), so a receiver can rebuild what it should have got.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "hexapod/dds/profiles.hpp"
#include "hexapod/dds/types.hpp"

namespace hexapod::dds::test {

inline constexpr std::int32_t kBaseSec = 1'700'000'000;

inline std_msgs::msg::Header header_for(int i, const char* frame) {
  std_msgs::msg::Header h;
  builtin_interfaces::msg::Time t;
  t.sec(kBaseSec + i);
  t.nanosec(static_cast<std::uint32_t>(i) * 1000u);
  h.stamp(t);
  h.frame_id(frame);
  return h;
}

inline int index_of(const std_msgs::msg::Header& h) { return h.stamp().sec() - kBaseSec; }

template <class T>
T make_sample(int i);

template <>
inline sensor_msgs::msg::JointState make_sample<sensor_msgs::msg::JointState>(int i) {
  sensor_msgs::msg::JointState m;
  m.header(header_for(i, ""));
  for (int k = 0; k < 18; ++k) {
    m.name().push_back("joint_" + std::to_string(k));
    m.position().push_back(0.001 * i + 0.01 * k);
    m.velocity().push_back(-0.5 * k);
    m.effort().push_back(0.1 * k);
  }
  return m;
}

template <>
inline sensor_msgs::msg::Imu make_sample<sensor_msgs::msg::Imu>(int i) {
  sensor_msgs::msg::Imu m;
  m.header(header_for(i, "imu"));
  m.orientation().x(0.01 * i);
  m.angular_velocity().y(-0.2);
  m.linear_acceleration().z(9.81);
  m.orientation_covariance()[0] = -1.0;
  return m;
}

template <>
inline hexapod_msgs::msg::JointCommand make_sample<hexapod_msgs::msg::JointCommand>(int i) {
  hexapod_msgs::msg::JointCommand m;
  m.header(header_for(i, ""));
  for (int k = 0; k < 18; ++k) m.position().push_back(-0.3 + 0.02 * k + 0.001 * i);
  m.state_stamp(header_for(i - 1, "").stamp());
  m.state_seq(static_cast<std::uint64_t>(i) + 100);
  m.seq(static_cast<std::uint64_t>(i));
  return m;
}

template <>
inline hexapod_msgs::msg::StabilityState make_sample<hexapod_msgs::msg::StabilityState>(int i) {
  hexapod_msgs::msg::StabilityState m;
  m.header(header_for(i, "G"));
  m.cog().z(0.14);
  m.cog_projection().x(0.001 * i);
  m.ideal_cog().y(0.01);
  geometry_msgs::msg::Point32 p;
  for (int k = 0; k < 3; ++k) {
    p.x(static_cast<float>(k));
    p.y(static_cast<float>(k * k));
    m.support_polygon().points().push_back(p);
  }
  m.stability_margin(0.04);
  m.e_x(0.001);
  m.e_y(-0.002);
  m.theta_c_x(0.01);
  m.theta_c_y(-0.01);
  m.phase(hexapod_msgs::msg::GaitState_Constants::PHASE_STEP_3);
  m.supporting_set(hexapod_msgs::msg::StabilityState_Constants::SET_A);
  m.controller(hexapod_msgs::msg::GaitCommand_Constants::CONTROLLER_FUZZY_PD);
  m.statically_stable(true);
  return m;
}

template <>
inline hexapod_msgs::msg::GaitCommand make_sample<hexapod_msgs::msg::GaitCommand>(int i) {
  hexapod_msgs::msg::GaitCommand m;
  m.header(header_for(i, ""));
  m.command(hexapod_msgs::msg::GaitCommand_Constants::WALK);
  m.step_length(0.04);
  m.step_height(0.03);
  m.period(1.6);
  m.controller(hexapod_msgs::msg::GaitCommand_Constants::CONTROLLER_LINEAR_PD_SMALL);
  m.command_id(static_cast<std::uint32_t>(i));
  return m;
}

template <>
inline hexapod_msgs::msg::GaitState make_sample<hexapod_msgs::msg::GaitState>(int i) {
  hexapod_msgs::msg::GaitState m;
  m.header(header_for(i, ""));
  m.phase(hexapod_msgs::msg::GaitState_Constants::PHASE_STEP_1);
  m.cycle_count(static_cast<std::uint32_t>(i));
  m.last_command_id(3);
  m.last_command_accepted(false);
  m.reason("step_height is not finite");
  m.fault(true);
  m.fault_reason("imu: deadline missed");
  return m;
}

template <>
inline diagnostic_msgs::msg::DiagnosticArray make_sample<diagnostic_msgs::msg::DiagnosticArray>(int i) {
  diagnostic_msgs::msg::DiagnosticArray m;
  m.header(header_for(i, ""));
  diagnostic_msgs::msg::DiagnosticStatus s;
  s.level(diagnostic_msgs::msg::DiagnosticStatus_Constants::ERROR);
  s.name("hexapod_gateway");
  s.message("safe state");
  s.hardware_id("loopback");
  diagnostic_msgs::msg::KeyValue kv;
  kv.key("commands_missed");
  kv.value(std::to_string(i));
  s.values().push_back(kv);
  m.status().push_back(s);
  return m;
}

// Which topic, and with which profile, each type travels on.
template <class T>
struct TopicOf;
template <>
struct TopicOf<sensor_msgs::msg::JointState> {
  static constexpr std::string_view name = "joint_states";
  static constexpr EndpointProfile profile = profiles::kSensorStream;
};
template <>
struct TopicOf<sensor_msgs::msg::Imu> {
  static constexpr std::string_view name = "imu";
  static constexpr EndpointProfile profile = profiles::kSensorStream;
};
template <>
struct TopicOf<hexapod_msgs::msg::JointCommand> {
  static constexpr std::string_view name = "joint_commands";
  static constexpr EndpointProfile profile = profiles::kCommandStream;
};
template <>
struct TopicOf<hexapod_msgs::msg::StabilityState> {
  static constexpr std::string_view name = "stability";
  static constexpr EndpointProfile profile = profiles::kState;
};
template <>
struct TopicOf<hexapod_msgs::msg::GaitCommand> {
  static constexpr std::string_view name = "gait_command";
  static constexpr EndpointProfile profile = profiles::kGaitCommand;
};
template <>
struct TopicOf<hexapod_msgs::msg::GaitState> {
  static constexpr std::string_view name = "gait_state";
  static constexpr EndpointProfile profile = profiles::kState;
};
template <>
struct TopicOf<diagnostic_msgs::msg::DiagnosticArray> {
  static constexpr std::string_view name = "/diagnostics";
  static constexpr EndpointProfile profile = profiles::kDiagnostics;
};

}  // namespace hexapod::dds::test
