// ROS 2 messages for the MCAP tests: their ros2msg schemas (the .msg text with its dependencies,
// as rosbag2 stores it) and CDR payloads serialized by hand (little-endian, encapsulation header
// 00 01 00 00, each primitive aligned to its size from the end of that header). The values are a
// function of the message's per-channel sequence number, so tests/mcap/js/check_mcap.mjs can
// recompute them; keep the two in step.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace hexapod::mcap::test {

inline const char* const kSeparator =
    "================================================================================\n";

inline std::string time_msg() {
  return std::string(kSeparator) + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
}

inline std::string header_msg() {
  return std::string(kSeparator) + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
         time_msg();
}

inline std::string joint_state_schema() {
  return "std_msgs/Header header\n\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n" +
         header_msg();
}

inline std::string imu_schema() {
  return "std_msgs/Header header\n\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n\n"
         "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n\n"
         "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n" +
         header_msg() + kSeparator +
         "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n" + kSeparator +
         "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
}

inline std::string string_schema() { return "string data\n"; }

// rosbag2's form of a writer's QoS, which the ros2 profile asks channels to carry.
inline const char* const kOfferedQos =
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 2147483647\n"
    "    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n"
    "  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n"
    "  avoid_ros_namespace_conventions: false\n";

// Plain CDR, little-endian.
class Cdr {
 public:
  explicit Cdr(std::vector<std::uint8_t>& out) : b_(out) {
    b_.clear();
    b_.insert(b_.end(), {0x00, 0x01, 0x00, 0x00});
  }
  void i32(std::int32_t v) { put(&v, 4); }
  void u32(std::uint32_t v) { put(&v, 4); }
  void f64(double v) { put(&v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }
  void header(std::uint64_t stamp_ns, const std::string& frame_id) {
    i32(static_cast<std::int32_t>(stamp_ns / 1000000000U));
    u32(static_cast<std::uint32_t>(stamp_ns % 1000000000U));
    str(frame_id);
  }
  void f64s(const std::vector<double>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    for (double x : v) f64(x);
  }

 private:
  // This host and the wire are little-endian (x86-64, arm64).
  void put(const void* v, std::size_t n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
    const auto* p = static_cast<const std::uint8_t*>(v);
    b_.insert(b_.end(), p, p + n);
  }
  std::vector<std::uint8_t>& b_;
};

inline std::vector<std::string> joint_names() {
  std::vector<std::string> names;
  for (const char* leg : {"FR1", "FL1", "FR2", "FL2", "FR3", "FL3"})
    for (const char* joint : {"coxa", "femur", "tibia"}) names.push_back(std::string(leg) + "_" + joint);
  return names;
}

// Values exact in binary (multiples of 1/8), so both languages compute the same doubles.
inline void joint_state(std::vector<std::uint8_t>& out, std::uint32_t seq, std::uint64_t stamp_ns) {
  Cdr c(out);
  c.header(stamp_ns, "base_link");
  const auto names = joint_names();
  c.u32(static_cast<std::uint32_t>(names.size()));
  for (const auto& n : names) c.str(n);
  std::vector<double> position;
  for (std::size_t i = 0; i < names.size(); ++i) position.push_back((seq % 1000) * 0.25 + static_cast<double>(i));
  c.f64s(position);
  c.f64s(seq % 3 == 0 ? std::vector<double>(names.size(), -0.5) : std::vector<double>{});  // velocity
  c.f64s({});                                                                              // effort
}

inline void imu(std::vector<std::uint8_t>& out, std::uint32_t seq, std::uint64_t stamp_ns) {
  Cdr c(out);
  c.header(stamp_ns, "imu_link");
  const double s = seq % 4096;
  for (double q : {0.0, 0.0, s * 0.125, 1.0}) c.f64(q);
  for (int i = 0; i < 9; ++i) c.f64(i * 0.125);
  for (double w : {s, -s, 0.5}) c.f64(w);
  for (int i = 0; i < 9; ++i) c.f64(i == 0 ? -1.0 : 0.0);
  for (double a : {0.0, 0.0, 9.8125}) c.f64(a);
  for (int i = 0; i < 9; ++i) c.f64(0.0);
}

inline std::string log_text(std::uint32_t seq) {
  return "log " + std::to_string(seq) + ": " + std::string(seq % 50, 'x') + " \xC2\xB5";
}

inline void string_msg(std::vector<std::uint8_t>& out, std::uint32_t seq) {
  Cdr c(out);
  c.str(log_text(seq));
}

}  // namespace hexapod::mcap::test
