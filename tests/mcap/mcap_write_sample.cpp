// Writes an MCAP file as hexapod_record will: three ROS 2 topics with ros2msg schemas and real CDR
// payloads, in several chunks. Prints what it wrote as JSON for tests/mcap/js/check_mcap.mjs.
//
//   mcap_write_sample OUT.mcap [zstd|none]
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "hexapod/mcap/writer.hpp"
#include "ros2_samples.hpp"

namespace mcap = hexapod::mcap;
namespace sample = hexapod::mcap::test;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::strcmp(argv[2], "zstd") != 0 && std::strcmp(argv[2], "none") != 0)) {
    std::fprintf(stderr, "usage: %s OUT.mcap [zstd|none]\n", argv[0]);
    return 2;
  }
  try {
    mcap::WriterOptions options;
    options.compression =
        argc == 3 && std::strcmp(argv[2], "none") == 0 ? mcap::Compression::none : mcap::Compression::zstd;
    options.chunk_size = 256 * 1024;
    options.flush_interval = std::chrono::milliseconds(0);
    mcap::Writer w(argv[1], options);
    const std::map<std::string, std::string> qos = {{"offered_qos_profiles", sample::kOfferedQos}};
    const auto joint_states =
        w.add_channel(w.add_schema("sensor_msgs/msg/JointState", "ros2msg", sample::joint_state_schema()),
                      "/joint_states", "cdr", qos);
    const auto imu =
        w.add_channel(w.add_schema("sensor_msgs/msg/Imu", "ros2msg", sample::imu_schema()), "/imu", "cdr", qos);
    const auto log = w.add_channel(w.add_schema("std_msgs/msg/String", "ros2msg", sample::string_schema()),
                                   "/hexapod/log", "cdr", qos);

    // 3 s of a 500 Hz IMU, 250 Hz joint states and a 25 Hz log, interleaved by time.
    constexpr std::uint64_t kStart = 1700000000000000000ULL;
    std::uint32_t n_js = 0, n_imu = 0, n_log = 0;
    std::vector<std::uint8_t> payload;
    for (std::uint32_t tick = 0; tick < 1500; ++tick) {
      const std::uint64_t t = kStart + tick * 2000000ULL;
      sample::imu(payload, n_imu, t);
      w.write(imu, n_imu++, t, t - 100000, payload.data(), payload.size());
      if (tick % 2 == 0) {
        sample::joint_state(payload, n_js, t);
        w.write(joint_states, n_js++, t, t - 200000, payload.data(), payload.size());
      }
      if (tick % 20 == 0) {
        sample::string_msg(payload, n_log);
        w.write(log, n_log++, t, t, payload.data(), payload.size());
      }
    }
    w.close();
    const auto s = w.stats();
    std::printf(
        "{\"file\": \"%s\", \"compression\": \"%s\", \"messages\": %llu, \"chunks\": %u, \"bytes\": %llu, "
        "\"start\": \"%llu\", \"topics\": {\"/joint_states\": {\"count\": %u, \"schema\": "
        "\"sensor_msgs/msg/JointState\"}, "
        "\"/imu\": {\"count\": %u, \"schema\": \"sensor_msgs/msg/Imu\"}, "
        "\"/hexapod/log\": {\"count\": %u, \"schema\": \"std_msgs/msg/String\"}}}\n",
        argv[1], options.compression == mcap::Compression::zstd ? "zstd" : "",
        static_cast<unsigned long long>(s.message_count), s.chunk_count,
        static_cast<unsigned long long>(s.bytes_written), static_cast<unsigned long long>(kStart), n_js, n_imu, n_log);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcap_write_sample: %s\n", e.what());
    return 1;
  }
}
