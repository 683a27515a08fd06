// Many participants on one domain with the plain loopback profile (docs/scale.md): six robots
// (twelve participants), then this test's own participant, the thirteenth. It must see every
// gateway's /diagnostics writer and every robot's joint commands. Those commands flow only when a
// robot's gateway and control found each other, which the last robots (participant ids 10, 11)
// never did while the profile listed 127.0.0.1 as its only initial peer: Fast DDS then announced
// only to the ports of participant ids 0-3, and participants with ids >= 4 never met.
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/profiles.hpp"
#include "robot_processes.hpp"
#include "udp_ports.hpp"
#include "wait.hpp"

namespace hexapod::interop_test {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;

constexpr int kRobots = 6;

TEST(ManyParticipants, ThirteenOnThePlainLoopbackProfileAllFindEachOther) {
  const std::uint32_t domain = dds::test::random_domain();
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  // A participant has its id once it bound its unicast ports (Fast DDS takes the first free one),
  // seen in /proc: a participant of the test's made to watch the robots start would take an id
  // itself (it must be the thirteenth).
  const auto ports = dds::domain_ports(domain);
  std::vector<std::unique_ptr<RobotProcesses>> robots;
  for (int i = 1; i <= kRobots; ++i) {
    RobotOptions o;
    o.ros_namespace = "r" + std::to_string(i);
    o.profile = std::string(profiles::kParticipantLoopback);
    robots.push_back(std::make_unique<RobotProcesses>(o));
    const RobotProcesses& r = *robots.back();
    ASSERT_TRUE(hexapod::test::wait_until(
        [&] {
          // + 10: the unicast ports (7410 + 250 d + 2 id), not the shared multicast one
          return hexapod::test::has_udp_port_in(r.gateway_pid(), ports.first + 10, ports.last) &&
                 hexapod::test::has_udp_port_in(r.control_pid(), ports.first + 10, ports.last);
        },
        std::chrono::seconds(10)))
        << "robot r" << i << " bound no port of domain " << domain << " within 10 s\n" << r.logs();
  }
  dds::ContextOptions co;
  co.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  co.participant_profile = std::string(profiles::kParticipantLoopback);
  dds::Context ctx(co);
  auto diagnostics = ctx.create_reader<diagnostic_msgs::msg::DiagnosticArray>("/diagnostics", profiles::kDiagnostics.reader);
  std::vector<dds::Reader<hexapod_msgs::msg::JointCommand>> commands;
  for (int i = 1; i <= kRobots; ++i)
    commands.push_back(ctx.create_reader<hexapod_msgs::msg::JointCommand>("/r" + std::to_string(i) + "/joint_commands",
                                                                           profiles::kCommandStream.reader));
  // A late joiner may wait for the others' next announcement (250 ms in the profiles) and a lost
  // packet's repeat on a loaded machine.
  std::set<int> commanding;
  const auto end = Clock::now() + std::chrono::seconds(20);
  // Two /diagnostics writers per robot: its gateway's and its control's.
  while (Clock::now() < end && (commanding.size() < kRobots || diagnostics.status().matched_writers < 2 * kRobots)) {
    hexapod_msgs::msg::JointCommand c;
    for (int i = 0; i < kRobots; ++i)
      if (commands[static_cast<std::size_t>(i)].take_latest(c)) commanding.insert(i + 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::string logs;
  for (auto& r : robots) logs += r->logs() + "\n";
  EXPECT_EQ(diagnostics.status().matched_writers, 2 * kRobots) << logs;
  EXPECT_EQ(commanding.size(), static_cast<std::size_t>(kRobots)) << logs;
  for (auto& r : robots) EXPECT_TRUE(r->running()) << r->logs();
}

}  // namespace
}  // namespace hexapod::interop_test
