// Monitoring across machines, emulated with two network namespaces joined by a veth pair: the
// robot's services (gateway --backend loopback, control) in one, hexapod_monitor, hexapod_cmd and
// the Cyclone client in the other, with the network participant profiles of qos/hexapod_qos.xml.
// Once with simple (multicast) discovery, once with every participant a client of a Fast DDS
// discovery server (ROS_DISCOVERY_SERVER) and no multicast route.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "netns.hpp"
#include "robot_processes.hpp"

namespace hexapod::interop_test {
namespace {

constexpr const char* kTopics[] = {"joint_states", "imu", "joint_commands", "stability", "gait_state", "diagnostics"};

RobotOptions robot_side(const NetnsPair& net) {
  RobotOptions o;
  o.profile = "hexapod_participant_robot_net";
  o.netns = net.robot();
  return o;
}
RobotOptions monitor_side(const NetnsPair& net) {
  RobotOptions o;
  o.profile = "hexapod_participant_monitor_net";
  o.netns = net.monitor();
  return o;
}

// A tool run to completion in the monitor's namespace; exit code, stdout + stderr in *out.
int run_remote(const NetnsPair& net, const std::string& exe, std::vector<std::string> args, std::string* out) {
  auto argv = service_args(exe, monitor_side(net));
  argv.insert(argv.begin() + 1, args.begin(), args.end());
  Child c(in_netns(net.monitor(), argv), dds::test::temp_path(exe + ".err"), dds::test::temp_path(exe + ".out"));
  const auto rc = c.wait(std::chrono::seconds(60));
  *out = c.stdout_text() + "\n" + c.stderr_text();
  return rc.value_or(-1);
}

nlohmann::json last_json_line(const std::string& out) {
  std::istringstream in(out);
  nlohmann::json last;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() == '{') last = nlohmann::json::parse(line);
  return last;
}

class Network : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    unsetenv("ROS_DISCOVERY_SERVER");
  }
  void TearDown() override {
    unsetenv("ROS_DISCOVERY_SERVER");
  }

  // From the monitor's side: a command is accepted, then the monitor receives every topic.
  static void expect_every_topic_from_the_monitor_side(const NetnsPair& net, RobotProcesses& robot) {
    std::string out;
    ASSERT_EQ(run_remote(net, "hexapod_cmd", {"stand", "--timeout", "20"}, &out), 0) << out << robot.logs();
    ASSERT_EQ(run_remote(net, "hexapod_monitor", {"--json", "--duration", "3", "--refresh", "0.5"}, &out), 0) << out;
    const auto j = last_json_line(out);
    ASSERT_TRUE(j.is_object()) << out;
    for (const char* topic : kTopics) {
      EXPECT_GT(j["topics"][topic]["count"].get<int>(), 0) << topic << "\n" << out;
      EXPECT_GE(j["topics"][topic]["matched"].get<int>(), 1) << topic;
    }
    EXPECT_GT(j["topics"]["joint_states"]["count"].get<int>(), 50) << out;  // 50 Hz for 3 s
    EXPECT_TRUE(j["gait"].is_object()) << out;  // a HOLD after a deadline missed under load is allowed
    EXPECT_TRUE(robot.running()) << robot.logs();
  }
};

TEST_F(Network, MonitorAndCycloneClientOnAnotherHostWithMulticastDiscovery) {
  NetnsPair net(/*multicast_route=*/true);
  RobotProcesses robot(robot_side(net));
  expect_every_topic_from_the_monitor_side(net, robot);

  // The second vendor from the monitoring host too, on its 10.200.0.2 interface only.
  setenv("CYCLONEDDS_URI",
         "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"10.200.0.2\"/>"
         "</Interfaces></General></Domain></CycloneDDS>",
         1);
  Child cyclone(in_netns(net.monitor(), {HEXAPOD_CYCLONE_CLIENT, "--joint-names", joint_names_csv(), "--timeout", "40"}),
                dds::test::temp_path("cyclone.err"), dds::test::temp_path("cyclone.out"));
  EXPECT_EQ(cyclone.wait(std::chrono::seconds(60)).value_or(-1), 0) << cyclone.stdout_text() << cyclone.stderr_text();
  unsetenv("CYCLONEDDS_URI");
}

TEST_F(Network, MonitorOnAnotherHostThroughADiscoveryServer) {
  NetnsPair net(/*multicast_route=*/false);
  Child server(in_netns(net.robot(), {HEXAPOD_FAST_DISCOVERY_SERVER, "-i", "0", "-l", NetnsPair::kRobotAddress, "-p", "11811"}),
               dds::test::temp_path("server.err"), dds::test::temp_path("server.out"));
  setenv("ROS_DISCOVERY_SERVER", "10.200.0.1:11811", 1);
  RobotProcesses robot(robot_side(net));
  expect_every_topic_from_the_monitor_side(net, robot);
  EXPECT_TRUE(server.running()) << server.stdout_text() << server.stderr_text();
}

}  // namespace
}  // namespace hexapod::interop_test
