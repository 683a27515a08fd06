// Fuzzes the type support of every topic type (hexapod/dds/checked_type.hpp): the first byte picks
// the type, the rest is the payload as it would come off the wire. Whatever it is, deserialize
// returns (no exception, no overflow), its verdict matches last_rejection(), and what it accepts
// serialises to bytes that read back as themselves (a wire empty string of length 0 comes back as
// length 1 with its NUL, so the first serialisation may differ from the input).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "hexapod/dds/types.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

template <class T>
void one(const std::uint8_t* data, std::size_t size) {
  typename hexapod::dds::PubSubTypeOf<T>::type type;
  SerializedPayload_t in(static_cast<std::uint32_t>(size + 1));
  if (size > 0) std::memcpy(in.data, data, size);
  in.length = static_cast<std::uint32_t>(size);
  T sample;
  const bool ok = type.deserialize(&in, &sample);
  check(ok == (hexapod::dds::last_rejection() == hexapod::dds::Rejection::kNone));
  if (!ok) return;
  SerializedPayload_t out(type.getSerializedSizeProvider(&sample)());
  check(type.serialize(&sample, &out));
  T again;
  check(type.deserialize(&out, &again));
  SerializedPayload_t out2(type.getSerializedSizeProvider(&again)());
  check(type.serialize(&again, &out2));
  check(out2.length == out.length && std::memcmp(out.data, out2.data, out.length) == 0);
}

using Fn = void (*)(const std::uint8_t*, std::size_t);
const Fn kTypes[] = {
    one<builtin_interfaces::msg::Time>,        one<std_msgs::msg::Header>,
    one<geometry_msgs::msg::Point>,            one<geometry_msgs::msg::Point32>,
    one<geometry_msgs::msg::Polygon>,          one<geometry_msgs::msg::Quaternion>,
    one<geometry_msgs::msg::Vector3>,          one<geometry_msgs::msg::Twist>,
    one<sensor_msgs::msg::JointState>,         one<sensor_msgs::msg::Imu>,
    one<diagnostic_msgs::msg::KeyValue>,       one<diagnostic_msgs::msg::DiagnosticStatus>,
    one<diagnostic_msgs::msg::DiagnosticArray>, one<hexapod_msgs::msg::JointCommand>,
    one<hexapod_msgs::msg::StabilityState>,    one<hexapod_msgs::msg::GaitCommand>,
    one<hexapod_msgs::msg::GaitState>,         one<hexapod_msgs::msg::SimTruth>,
    one<std_msgs::msg::String>,                one<tf2_msgs::msg::TFMessage>,
    one<visualization_msgs::msg::MarkerArray>, one<hexapod_msgs::msg::GatewayStatus>,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  kTypes[data[0] % (sizeof kTypes / sizeof kTypes[0])](data + 1, size - 1);
  return 0;
}
