#include "hexapod/service/convert.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace hexapod::service {
namespace {

std::string check_positions(const std::vector<std::string>& names, const std::vector<double>& position,
                            const RobotModel& model, JointVector& q) {
  if (position.size() != kJoints)
    return "expected " + std::to_string(kJoints) + " positions, got " + std::to_string(position.size());
  if (!names.empty()) {
    if (names.size() != kJoints) return "expected 0 or " + std::to_string(kJoints) + " names, got " + std::to_string(names.size());
    for (std::size_t k = 0; k < kJoints; ++k)
      if (names[k] != model.joint(k).name)
        return "joint " + std::to_string(k) + " is '" + names[k] + "', expected '" + model.joint(k).name + "'";
  }
  for (std::size_t k = 0; k < kJoints; ++k) {
    if (!std::isfinite(position[k])) return "position of " + model.joint(k).name + " is not finite";
    q[k] = position[k];
  }
  return {};
}

}  // namespace

void init_joint_state(const RobotModel& model, sensor_msgs::msg::JointState& msg) {
  msg.name() = model.joint_names();
  msg.position().assign(kJoints, 0.0);
  msg.velocity().assign(kJoints, 0.0);
  msg.effort().assign(kJoints, 0.0);
  msg.header().frame_id("base_link");
}

void fill_joint_state(const hw::RobotState& s, const builtin_interfaces::msg::Time& stamp, sensor_msgs::msg::JointState& msg) {
  msg.header().stamp(stamp);
  for (std::size_t k = 0; k < kJoints; ++k) {
    msg.position()[k] = s.position[k];
    msg.velocity()[k] = s.velocity[k];
    msg.effort()[k] = s.effort[k];
  }
}

void fill_imu(const hw::ImuSample& imu, const builtin_interfaces::msg::Time& stamp, sensor_msgs::msg::Imu& msg) {
  msg.header().stamp(stamp);
  msg.header().frame_id("imu_link");
  msg.orientation().w(imu.orientation[0]);
  msg.orientation().x(imu.orientation[1]);
  msg.orientation().y(imu.orientation[2]);
  msg.orientation().z(imu.orientation[3]);
  msg.angular_velocity().x(imu.angular_velocity[0]);
  msg.angular_velocity().y(imu.angular_velocity[1]);
  msg.angular_velocity().z(imu.angular_velocity[2]);
  msg.linear_acceleration().x(imu.linear_acceleration[0]);
  msg.linear_acceleration().y(imu.linear_acceleration[1]);
  msg.linear_acceleration().z(imu.linear_acceleration[2]);
  // ROS convention: covariance[0] = -1 marks "no estimate"; an invalid sample says so.
  msg.orientation_covariance()[0] = imu.valid ? 0.0 : -1.0;
}

std::string decode_joint_state(const sensor_msgs::msg::JointState& msg, const RobotModel& model, JointVector& q) {
  return check_positions(msg.name(), msg.position(), model, q);
}

// A goal beyond a joint's limits is a command error, refused whole (counted and reported by the
// gateway), never clamped into motion: a controller that asks for it is wrong.
std::string decode_joint_command(const hexapod_msgs::msg::JointCommand& msg, const RobotModel& model, JointVector& q) {
  if (std::string why = check_positions(msg.name(), msg.position(), model, q); !why.empty()) return why;
  constexpr double kSlack = 1e-6;  // rad: a goal computed at the limit itself
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = model.joint(k);
    if (q[k] < j.lower - kSlack || q[k] > j.upper + kSlack) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "goal of %s %.4f rad outside its limits [%.4f, %.4f] rad", j.name.c_str(), q[k], j.lower, j.upper);
      return buf;
    }
  }
  return {};
}

std::string decode_imu(const sensor_msgs::msg::Imu& msg, double& gamma, double& beta) {
  if (msg.orientation_covariance()[0] == -1.0) return "IMU reports no orientation estimate";
  const Eigen::Quaterniond q(msg.orientation().w(), msg.orientation().x(), msg.orientation().y(), msg.orientation().z());
  if (!q.coeffs().allFinite()) return "IMU orientation is not finite";
  const double n = q.norm();
  if (std::abs(n - 1.0) > 0.05) return "IMU orientation is not a unit quaternion (norm " + std::to_string(n) + ")";
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();  // = Rz(phi) Ry(beta) Rx(gamma), Eq. 7
  gamma = std::atan2(R(2, 1), R(2, 2));
  beta = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  return {};
}

void fill_stability(const Stability& s, const builtin_interfaces::msg::Time& stamp, hexapod_msgs::msg::StabilityState& msg) {
  msg.header().stamp(stamp);
  msg.header().frame_id("G");
  msg.cog().x(s.cog.x());
  msg.cog().y(s.cog.y());
  msg.cog().z(s.cog.z());
  msg.cog_projection().x(s.cog_projection.x());
  msg.cog_projection().y(s.cog_projection.y());
  msg.cog_projection().z(0.0);
  msg.ideal_cog().x(s.ideal_cog.x());
  msg.ideal_cog().y(s.ideal_cog.y());
  msg.ideal_cog().z(0.0);
  auto& pts = msg.support_polygon().points();
  pts.resize(s.polygon.n);  // capacity stays at six after the first ticks
  for (std::size_t i = 0; i < s.polygon.n; ++i) {
    pts[i].x(static_cast<float>(s.polygon.vertex[i].x()));
    pts[i].y(static_cast<float>(s.polygon.vertex[i].y()));
    pts[i].z(0.0f);
  }
  msg.stability_margin(std::isfinite(s.margin) ? s.margin : -1.0);
  msg.e_x(s.e.x());
  msg.e_y(s.e.y());
  msg.theta_c_x(s.theta_c.x());
  msg.theta_c_y(s.theta_c.y());
  msg.phase(static_cast<std::uint8_t>(s.phase));
  msg.supporting_set(static_cast<std::uint8_t>(s.support));
  std::uint8_t legs = 0;
  for (std::size_t i = 0; i < kLegs; ++i) legs = static_cast<std::uint8_t>(legs | (s.supporting[i] ? 1u << i : 0u));
  msg.supporting_legs(legs);
  msg.controller(static_cast<std::uint8_t>(s.controller));
  msg.statically_stable(s.statically_stable);
}

std::string decode_gait_command(const hexapod_msgs::msg::GaitCommand& msg, GaitRequest& out, Refusal* kind) {
  Refusal ignored = Refusal::kNone;
  Refusal& k = kind != nullptr ? *kind : ignored;
  k = Refusal::kUnknownCommand;
  const bool renew = msg.command() == hexapod_msgs::msg::GaitCommand_Constants::RENEW;
  if (msg.command() > static_cast<std::uint8_t>(GaitCommandType::kRelax) && !renew)
    return "unknown command " + std::to_string(msg.command()) + " (STAND 0, WALK 1, STOP 2, RELAX 3, RENEW 4)";
  k = Refusal::kUnknownController;
  if (msg.controller() > static_cast<std::uint8_t>(ControllerMode::kFuzzy))
    return "unknown controller " + std::to_string(msg.controller()) + " (NONE 0, LINEAR_PD_SMALL 1, LINEAR_PD_LARGE 2, FUZZY_PD 3)";
  k = Refusal::kLease;
  const double lease = msg.lease_duration();
  if (!std::isfinite(lease) || lease < 0.0 || lease > kMaxWalkLease)
    return "lease_duration " + std::to_string(lease) + " s outside [0, " + std::to_string(static_cast<int>(kMaxWalkLease)) +
           "] s (0: the default of " + std::to_string(static_cast<int>(kDefaultWalkLease)) + " s; a longer walk is "
           "renewed by its sender with RENEW)";
  out.lease = lease == 0.0 ? kDefaultWalkLease : lease;
  out.renew = renew;
  out.type = renew ? GaitCommandType::kWalk : static_cast<GaitCommandType>(msg.command());
  out.controller = static_cast<ControllerMode>(msg.controller());
  k = Refusal::kUnknownCommand;
  if (msg.motion() > hexapod_msgs::msg::GaitCommand_Constants::MOTION_VELOCITY)
    return "unknown motion " + std::to_string(msg.motion()) + " (MOTION_STEP 0, MOTION_VELOCITY 1)";
  k = Refusal::kUnknownGait;
  if (msg.gait() > hexapod_msgs::msg::GaitCommand_Constants::GAIT_WAVE)
    return "unknown gait " + std::to_string(msg.gait()) + " (GAIT_TRIPOD 0, GAIT_RIPPLE 1, GAIT_WAVE 2)";
  out.params = {msg.step_length(), msg.step_height(), msg.period()};
  out.params.by_velocity = msg.motion() == hexapod_msgs::msg::GaitCommand_Constants::MOTION_VELOCITY;
  out.params.twist = {msg.linear_x(), msg.linear_y(), msg.angular_z()};
  out.params.gait = static_cast<GaitKind>(msg.gait());
  k = Refusal::kNone;
  return {};
}

std::string diagnostic_node(const std::string& ros_namespace, const std::string& node) {
  std::string ns = ros_namespace;
  if (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  return ns.empty() ? node : ns + "/" + node;
}

void to_diagnostics(const std::vector<hw::DiagStatus>& in, const std::string& node, const builtin_interfaces::msg::Time& stamp,
                    diagnostic_msgs::msg::DiagnosticArray& out) {
  const std::size_t slash = node.rfind('/');
  const std::string own = slash == std::string::npos ? node : node.substr(slash + 1);
  const std::string ns = slash == std::string::npos ? std::string() : node.substr(0, slash);
  out.header().stamp(stamp);
  out.status().resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    auto& d = out.status()[i];
    d.level(static_cast<std::uint8_t>(in[i].level));
    d.name(in[i].name == own ? node : node + ": " + in[i].name);
    d.message(in[i].message);
    d.hardware_id(ns.empty() ? in[i].hardware_id : ns + ": " + in[i].hardware_id);
    d.values().resize(in[i].values.size());
    for (std::size_t k = 0; k < in[i].values.size(); ++k) {
      d.values()[k].key(in[i].values[k].first);
      d.values()[k].value(in[i].values[k].second);
    }
  }
}

}  // namespace hexapod::service
