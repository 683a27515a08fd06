// hexapod_first_sample: how long a newcomer waits for a running robot's data. Creates a
// participant from a profile, a joint_states reader, and prints, in s from just before the
// participant: when the joint-state writer matched and when the first sample arrived.
// bench/dds/run_first_sample_bench.sh runs it 20 times per shipped profile beside a robot.
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "hexapod/dds/context.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hexapod_first_sample: time from a new participant to its first joint state of a running robot (bench tool)"};
  std::string qos = "qos/hexapod_qos.xml", profile = "hexapod_participant", ns = "hexapod";
  double timeout = 10.0;
  app.add_option("--qos", qos, "Fast DDS XML profile file")->capture_default_str();
  app.add_option("--profile", profile, "Participant profile")->capture_default_str();
  app.add_option("--namespace", ns, "Robot namespace")->capture_default_str();
  app.add_option("--timeout", timeout, "Give up after S seconds")->capture_default_str()->check(CLI::Range(0.1, 600.0));
  app.footer("Environment: ROS_DOMAIN_ID. Prints {\"matched_s\": .., \"first_sample_s\": ..}. Exit codes: 0 done, "
             "2 bad configuration, 4 no sample within --timeout, 64 bad command line.");
  CLI11_PARSE(app, argc, argv);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  try {
    hexapod::dds::ContextOptions o;
    o.qos_file = qos;
    o.participant_profile = profile;
    o.ros_namespace = ns;
    hexapod::dds::Context ctx(o);
    auto js = ctx.create_reader<sensor_msgs::msg::JointState>(hexapod::dds::topics::kJointStates,
                                                              hexapod::dds::profiles::kSensorStream.reader);
    double matched = -1.0;
    sensor_msgs::msg::JointState s;
    while (since() < timeout) {
      if (matched < 0.0 && js.status().matched_writers > 0) matched = since();
      if (js.take_latest(s)) {
        std::printf("{\"matched_s\": %.4f, \"first_sample_s\": %.4f}\n", matched < 0.0 ? since() : matched, since());
        return 0;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_first_sample: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "hexapod_first_sample: no joint state within %.1f s\n", timeout);
  return 4;
}
