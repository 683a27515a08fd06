// Test publisher, started by tests/dds in a process of its own:
//   dds_test_peer QOS_FILE DOMAIN NAMESPACE TOPIC COUNT PERIOD_MS LINGER_MS [go-on-sigusr1]
// Waits (up to 10 s) for one matched reader, publishes samples 0..COUNT-1 of TOPIC's type every
// PERIOD_MS, then keeps the writer alive for LINGER_MS without publishing, and exits 0.
// go-on-sigusr1: after the match, waits (up to 10 s) for SIGUSR1 too, which the test sends once its
// reader has matched this writer: a writer's match does not mean the reader matched it, and a
// reliable sample written before then can be lost with keep-last history.
// Any error (bad QoS file, unknown topic) is printed on stderr and exits 1, as a service would.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/domain.hpp"
#include "sample_data.hpp"

namespace {

bool g_wait_for_go = false;

// SIGUSR1 is blocked from main's start, so one sent early waits here instead of killing us.
bool wait_for_go() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  const timespec limit{10, 0};
  return sigtimedwait(&set, nullptr, &limit) == SIGUSR1;
}

template <class T>
int publish(hexapod::dds::Context& context, int count, int period_ms, int linger_ms) {
  using hexapod::dds::test::TopicOf;
  auto writer = context.create_writer<T>(TopicOf<T>::name, TopicOf<T>::profile.writer);
  if (!writer.wait_for_readers(1, std::chrono::seconds(10))) {
    std::fprintf(stderr, "dds_test_peer: no reader matched on %s\n", context.topic_name(TopicOf<T>::name).c_str());
    return 2;
  }
  if (g_wait_for_go && !wait_for_go()) {
    std::fprintf(stderr, "dds_test_peer: no SIGUSR1 from the test within 10 s\n");
    return 2;
  }
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    if (!writer.write(hexapod::dds::test::make_sample<T>(i))) {
      std::fprintf(stderr, "dds_test_peer: write %d failed\n", i);
      return 3;
    }
    next += std::chrono::milliseconds(period_ms);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(linger_ms));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8 && !(argc == 9 && std::string(argv[8]) == "go-on-sigusr1")) {
    std::fprintf(stderr, "usage: %s QOS_FILE DOMAIN NAMESPACE TOPIC COUNT PERIOD_MS LINGER_MS [go-on-sigusr1]\n", argv[0]);
    return 1;
  }
  g_wait_for_go = argc == 9;
  sigset_t usr1;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &usr1, nullptr);  // before any thread: Fast DDS's inherit the mask
  try {
    hexapod::dds::ContextOptions options;
    options.qos_file = argv[1];
    options.participant_profile = std::string(hexapod::dds::profiles::kParticipantLoopback);
    options.domain_id = hexapod::dds::parse_domain_id(argv[2]);
    options.ros_namespace = argv[3];
    hexapod::dds::Context context(options);
    const std::string topic = argv[4];
    const int count = std::atoi(argv[5]);
    const int period_ms = std::atoi(argv[6]);
    const int linger_ms = std::atoi(argv[7]);
    if (topic == "joint_states") return publish<sensor_msgs::msg::JointState>(context, count, period_ms, linger_ms);
    if (topic == "imu") return publish<sensor_msgs::msg::Imu>(context, count, period_ms, linger_ms);
    if (topic == "joint_commands") return publish<hexapod_msgs::msg::JointCommand>(context, count, period_ms, linger_ms);
    if (topic == "stability") return publish<hexapod_msgs::msg::StabilityState>(context, count, period_ms, linger_ms);
    if (topic == "gait_command") return publish<hexapod_msgs::msg::GaitCommand>(context, count, period_ms, linger_ms);
    if (topic == "gait_state") return publish<hexapod_msgs::msg::GaitState>(context, count, period_ms, linger_ms);
    if (topic == "diagnostics") {
      return publish<diagnostic_msgs::msg::DiagnosticArray>(context, count, period_ms, linger_ms);
    }
    std::fprintf(stderr, "dds_test_peer: unknown topic '%s'\n", topic.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_test_peer: %s\n", e.what());
    return 1;
  }
}
