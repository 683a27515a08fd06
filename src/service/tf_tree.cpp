#include "hexapod/service/tf_tree.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "hexapod/core/stability.hpp"

namespace hexapod::service {
namespace {

using visualization_msgs::msg::Marker;
namespace marker = visualization_msgs::msg::Marker_Constants;
namespace support = hexapod_msgs::msg::StabilityState_Constants;

void set_transform(geometry_msgs::msg::TransformStamped& t, const builtin_interfaces::msg::Time& stamp,
                   const std::string& parent, const std::string& child, const Iso3& T) {
  t.header().stamp(stamp);
  t.header().frame_id(parent);
  t.child_frame_id(child);
  const Vec3 p = T.translation();
  const Eigen::Quaterniond q(T.rotation());
  t.transform().translation().x(p.x());
  t.transform().translation().y(p.y());
  t.transform().translation().z(p.z());
  t.transform().rotation().x(q.x());
  t.transform().rotation().y(q.y());
  t.transform().rotation().z(q.z());
  t.transform().rotation().w(q.w());
}

geometry_msgs::msg::Point point(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

Marker& add_marker(visualization_msgs::msg::MarkerArray& out, std::size_t& n, const hexapod_msgs::msg::StabilityState& s,
                   const std::string& frame, std::int32_t type) {
  if (out.markers().size() <= n) out.markers().resize(n + 1);
  Marker& m = out.markers()[n];
  m.header().stamp(s.header().stamp());
  m.header().frame_id(frame);
  m.ns("stability");
  m.id(static_cast<std::int32_t>(n));
  m.type(type);
  m.action(marker::ADD);
  m.pose().position(point(0, 0, 0));
  m.pose().orientation().x(0.0);
  m.pose().orientation().y(0.0);
  m.pose().orientation().z(0.0);
  m.pose().orientation().w(1.0);
  m.lifetime().sec(1);  // a stream that stops takes its picture with it
  m.lifetime().nanosec(0);
  m.frame_locked(false);
  m.points().clear();
  m.text().clear();
  ++n;
  return m;
}

void color(Marker& m, float r, float g, float b) {
  m.color().r(r);
  m.color().g(g);
  m.color().b(b);
  m.color().a(1.0f);
}

void scale(Marker& m, double x, double y, double z) {
  m.scale().x(x);
  m.scale().y(y);
  m.scale().z(z);
}

}  // namespace

std::string frame_prefix_for(const std::string& ros_namespace) {
  std::string ns = ros_namespace;
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  return ns.empty() ? "" : ns + "/";
}

TfTree::TfTree(const RobotModel& model, std::string prefix)
    : tree_(interop::robot_tree(model)), prefix_(std::move(prefix)), G_(frame("G")), base_(frame("base_link")) {
  for (auto& j : tree_) {  // prefixed once: no string is built per message
    j.parent = frame(j.parent);
    j.child = frame(j.child);
  }
}

void TfTree::fill_static(const builtin_interfaces::msg::Time& stamp, tf2_msgs::msg::TFMessage& out) const {
  out.transforms().clear();
  for (const auto& j : tree_) {
    if (j.joint >= 0) continue;
    out.transforms().emplace_back();
    set_transform(out.transforms().back(), stamp, j.parent, j.child, j.origin);
  }
}

std::size_t TfTree::fill_dynamic(const JointVector& q, bool attitude_valid, double gamma, double beta,
                                      const builtin_interfaces::msg::Time& stamp, tf2_msgs::msg::TFMessage& out) const {
  auto& ts = out.transforms();
  std::size_t n = 0;
  auto next = [&]() -> geometry_msgs::msg::TransformStamped& {
    if (ts.size() <= n) ts.resize(n + 1);
    return ts[n++];
  };
  if (attitude_valid && std::isfinite(gamma) && std::isfinite(beta)) {
    const Iso3 G_base(rotation_Rp(gamma, beta, 0.0) * interop::base_from_frame0().rotation().transpose());
    set_transform(next(), stamp, G_, base_, G_base);
  }
  for (const auto& j : tree_) {
    if (j.joint < 0) continue;
    const double qj = q[static_cast<std::size_t>(j.joint)];
    if (!std::isfinite(qj)) continue;
    set_transform(next(), stamp, j.parent, j.child, interop::joint_pose(j, qj));
  }
  ts.resize(n);  // shrinking keeps the capacity
  return n;
}

double support_height(const RobotModel& model, const JointVector& q, double gamma, double beta, std::uint8_t supporting_legs) {
  const Mat3 R_p = rotation_Rp(gamma, beta, 0.0);
  double sum = 0.0;
  int n = 0;
  for (std::size_t leg = 0; leg < kLegs; ++leg) {
    if ((supporting_legs & (1u << leg)) == 0) continue;
    sum += (R_p * foot_position(model.legs[leg], leg_angles(q, leg))).z();
    ++n;
  }
  return n > 0 && std::isfinite(sum) ? sum / n : std::nan("");
}

void fill_stability_markers(const hexapod_msgs::msg::StabilityState& s, const std::string& frame, double ground_z,
                            visualization_msgs::msg::MarkerArray& out) {
  const double z = std::isfinite(ground_z) ? ground_z : 0.0;
  const bool supported = s.supporting_set() != support::NO_SUPPORT && s.support_polygon().points().size() >= 3;
  std::size_t n = 0;
  if (supported) {
    Marker& polygon = add_marker(out, n, s, frame, marker::LINE_STRIP);
    for (const auto& p : s.support_polygon().points()) polygon.points().push_back(point(p.x(), p.y(), z));
    polygon.points().push_back(polygon.points().front());  // closed
    scale(polygon, 0.003, 0.0, 0.0);                        // line width, m
    if (s.statically_stable()) color(polygon, 0.1f, 0.8f, 0.2f);
    else color(polygon, 0.9f, 0.1f, 0.1f);

    Marker& cog = add_marker(out, n, s, frame, marker::SPHERE);
    cog.pose().position(point(s.cog_projection().x(), s.cog_projection().y(), z));
    scale(cog, 0.012, 0.012, 0.012);
    color(cog, 1.0f, 0.5f, 0.0f);

    Marker& ideal = add_marker(out, n, s, frame, marker::SPHERE);
    ideal.pose().position(point(s.ideal_cog().x(), s.ideal_cog().y(), z));
    scale(ideal, 0.012, 0.012, 0.012);
    color(ideal, 0.1f, 0.3f, 1.0f);

    Marker& error = add_marker(out, n, s, frame, marker::ARROW);  // e: from the COG to where it should be
    error.points().push_back(point(s.cog_projection().x(), s.cog_projection().y(), z));
    error.points().push_back(point(s.ideal_cog().x(), s.ideal_cog().y(), z));
    scale(error, 0.003, 0.006, 0.006);  // shaft and head diameters, head length
    color(error, 1.0f, 0.5f, 0.0f);
  }
  Marker& text = add_marker(out, n, s, frame, marker::TEXT_VIEW_FACING);
  text.pose().position(point(s.ideal_cog().x(), s.ideal_cog().y(), z + 0.05));
  scale(text, 0.0, 0.0, 0.015);  // text height, m
  color(text, 1.0f, 1.0f, 1.0f);
  char buf[64];
  if (supported) std::snprintf(buf, sizeof buf, "margin %.1f mm", s.stability_margin() * 1000.0);
  else std::snprintf(buf, sizeof buf, "no support (relaxed)");
  text.text(buf);
  out.markers().resize(n);
}

}  // namespace hexapod::service
