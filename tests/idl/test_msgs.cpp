// Every generated type survives a serialise/deserialise round trip through its PubSubType, and is
// registered under the ROS 2 name pkg::msg::dds_::X_ with XCDR1 little-endian encapsulation.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "hexapod/dds/types.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class T>
T round_trip(const T& in, const std::string& expected_name) {
  typename hexapod::dds::PubSubTypeOf<T>::type type;
  EXPECT_EQ(std::string(type.getName()), expected_name);
  T copy = in;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  // RTPS encapsulation header: CDR_LE (0x0001), as ROS 2 writes it.
  EXPECT_GE(payload.length, 4u);
  EXPECT_EQ(payload.data[0], 0x00);
  EXPECT_EQ(payload.data[1], 0x01);
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

builtin_interfaces::msg::Time stamp(std::int32_t sec, std::uint32_t nanosec) {
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(nanosec);
  return t;
}

std_msgs::msg::Header header(const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(stamp(1700000000, 123456789));
  h.frame_id(frame);
  return h;
}

geometry_msgs::msg::Point point(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}

TEST(Msgs, TimeBytesAreCdrOfTwoIntegers) {
  builtin_interfaces::msg::TimePubSubType type;
  auto t = stamp(-2, 300000000);
  SerializedPayload_t payload(type.getSerializedSizeProvider(&t)());
  ASSERT_TRUE(type.serialize(&t, &payload));
  // Header 00 01 00 00, int32 -2 LE, uint32 3e8 LE: what any ROS 2 node sends for {-2, 3e8}.
  const std::uint8_t expected[] = {0x00, 0x01, 0x00, 0x00, 0xfe, 0xff, 0xff, 0xff, 0x00, 0xa3, 0xe1, 0x11};
  ASSERT_EQ(payload.length, sizeof(expected));
  EXPECT_EQ(std::memcmp(payload.data, expected, sizeof(expected)), 0);
}

TEST(Msgs, StandardTypesRoundTrip) {
  auto t = stamp(-2, 300000000);
  EXPECT_EQ(round_trip(t, "builtin_interfaces::msg::dds_::Time_"), t);
  auto h = header("base_link");
  EXPECT_EQ(round_trip(h, "std_msgs::msg::dds_::Header_"), h);
  auto p = point(1.5, -2.25, 3.0);
  EXPECT_EQ(round_trip(p, "geometry_msgs::msg::dds_::Point_"), p);

  geometry_msgs::msg::Point32 p32;
  p32.x(0.5f);
  p32.y(-0.25f);
  p32.z(2.0f);
  EXPECT_EQ(round_trip(p32, "geometry_msgs::msg::dds_::Point32_"), p32);

  geometry_msgs::msg::Polygon polygon;
  for (int i = 0; i < 3; ++i) polygon.points().push_back(p32);
  polygon.points()[1].x(7.0f);
  EXPECT_EQ(round_trip(polygon, "geometry_msgs::msg::dds_::Polygon_"), polygon);

  geometry_msgs::msg::Quaternion q;
  EXPECT_EQ(q.w(), 1.0);  // @default (value=1.0) of the canonical message
  q.x(0.1);
  q.y(0.2);
  q.z(0.3);
  EXPECT_EQ(round_trip(q, "geometry_msgs::msg::dds_::Quaternion_"), q);

  geometry_msgs::msg::Vector3 v;
  v.x(9.81);
  EXPECT_EQ(round_trip(v, "geometry_msgs::msg::dds_::Vector3_"), v);

  sensor_msgs::msg::JointState js;
  js.header(h);
  for (int k = 0; k < 18; ++k) {
    js.name().push_back("joint_" + std::to_string(k));
    js.position().push_back(0.01 * k);
    js.velocity().push_back(-0.02 * k);
    js.effort().push_back(0.5 + k);
  }
  EXPECT_EQ(round_trip(js, "sensor_msgs::msg::dds_::JointState_"), js);

  sensor_msgs::msg::Imu imu;
  imu.header(h);
  imu.orientation(q);
  imu.angular_velocity(v);
  imu.linear_acceleration(v);
  imu.orientation_covariance()[0] = -1.0;
  imu.linear_acceleration_covariance()[8] = 0.04;
  EXPECT_EQ(round_trip(imu, "sensor_msgs::msg::dds_::Imu_"), imu);

  diagnostic_msgs::msg::KeyValue kv;
  kv.key("state");
  kv.value("safe");
  EXPECT_EQ(round_trip(kv, "diagnostic_msgs::msg::dds_::KeyValue_"), kv);

  diagnostic_msgs::msg::DiagnosticStatus status;
  status.level(diagnostic_msgs::msg::DiagnosticStatus_Constants::WARN);
  status.name("hexapod_gateway: commands");
  status.message("joint commands missing, holding");
  status.hardware_id("loopback");
  status.values().push_back(kv);
  EXPECT_EQ(round_trip(status, "diagnostic_msgs::msg::dds_::DiagnosticStatus_"), status);

  diagnostic_msgs::msg::DiagnosticArray array;
  array.header(h);
  array.status().push_back(status);
  array.status().push_back(status);
  EXPECT_EQ(round_trip(array, "diagnostic_msgs::msg::dds_::DiagnosticArray_"), array);
}

TEST(Msgs, HexapodTypesRoundTrip) {
  namespace hm = hexapod_msgs::msg;
  hm::JointCommand cmd;
  cmd.header(header(""));
  for (int k = 0; k < 18; ++k) cmd.position().push_back(-0.5 + 0.05 * k);
  cmd.state_stamp(stamp(1700000000, 999));
  cmd.state_seq(41);
  cmd.seq(42);
  EXPECT_EQ(round_trip(cmd, "hexapod_msgs::msg::dds_::JointCommand_"), cmd);

  hm::StabilityState s;
  s.header(header("G"));
  s.cog(point(0.001, -0.002, 0.14));
  s.cog_projection(point(0.001, -0.002, 0.0));
  s.ideal_cog(point(0.0, 0.01, 0.0));
  geometry_msgs::msg::Point32 corner;
  for (int i = 0; i < 3; ++i) {
    corner.x(static_cast<float>(i));
    s.support_polygon().points().push_back(corner);
  }
  s.stability_margin(0.045);
  s.e_x(-0.001);
  s.e_y(0.012);
  s.theta_c_x(0.002);
  s.theta_c_y(-0.003);
  s.phase(hm::GaitState_Constants::PHASE_STEP_2);
  s.supporting_set(hm::StabilityState_Constants::SET_B);
  s.controller(hm::GaitCommand_Constants::CONTROLLER_FUZZY_PD);
  s.statically_stable(true);
  EXPECT_EQ(round_trip(s, "hexapod_msgs::msg::dds_::StabilityState_"), s);

  hm::GaitCommand g;
  g.header(header(""));
  g.command(hm::GaitCommand_Constants::WALK);
  g.step_length(0.04);
  g.step_height(0.03);
  g.period(1.6);
  g.controller(hm::GaitCommand_Constants::CONTROLLER_LINEAR_PD_LARGE);
  g.command_id(7);
  g.lease_duration(2.5);
  EXPECT_EQ(round_trip(g, "hexapod_msgs::msg::dds_::GaitCommand_"), g);

  hm::GaitState gs;
  gs.header(header(""));
  gs.phase(hm::GaitState_Constants::PHASE_STEP_4);
  gs.cycle_count(12);
  gs.controller(hm::GaitCommand_Constants::CONTROLLER_NONE);
  gs.last_command_id(7);
  gs.last_command_accepted(false);
  gs.reason("step_length is NaN");
  gs.fault(true);
  gs.fault_reason("joint_states: deadline missed");
  EXPECT_EQ(round_trip(gs, "hexapod_msgs::msg::dds_::GaitState_"), gs);
}

TEST(Msgs, ConstantsHaveTheirDocumentedValues) {
  namespace hm = hexapod_msgs::msg;
  EXPECT_EQ(hm::GaitCommand_Constants::STAND, 0);
  EXPECT_EQ(hm::GaitCommand_Constants::WALK, 1);
  EXPECT_EQ(hm::GaitCommand_Constants::STOP, 2);
  EXPECT_EQ(hm::GaitCommand_Constants::RELAX, 3);
  EXPECT_EQ(hm::GaitCommand_Constants::CONTROLLER_FUZZY_PD, 3);
  EXPECT_EQ(hm::StabilityState_Constants::BOTH, 0);
  EXPECT_EQ(hm::StabilityState_Constants::SET_A, 1);
  EXPECT_EQ(hm::StabilityState_Constants::SET_B, 2);
  EXPECT_EQ(diagnostic_msgs::msg::DiagnosticStatus_Constants::STALE, 3);
}

}  // namespace
