// hexapod_state_publisher against the real services, read by the second vendor
// (hexapod_cyclone_viz, Cyclone DDS) with the QoS RViz and tf2 use: the URDF, /tf_static, /tf with
// every joint's frame turning while the robot walks, and the stability markers in frame G.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "robot_processes.hpp"

namespace hexapod::interop_test {
namespace {

class StatePublisherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
    setenv("CYCLONEDDS_URI", "file://" HEXAPOD_QOS_DIR "/cyclonedds_loopback.xml", 1);
  }
  static int run(std::vector<std::string> args, const std::string& name, std::string* out, std::chrono::seconds timeout) {
    Child c(args, dds::test::temp_path(name + ".err"), dds::test::temp_path(name + ".out"));
    const auto rc = c.wait(timeout);
    *out = c.stdout_text() + c.stderr_text();
    return rc.value_or(-1);
  }
  // Stands the robot, starts a walk, then runs the Cyclone reader to completion.
  static void walk_and_check(const RobotOptions& robot, const std::vector<std::string>& viz_args) {
    std::string out;
    auto cmd = [&](std::vector<std::string> what) {
      auto a = service_args("hexapod_cmd", robot);
      a.insert(a.begin() + 1, what.begin(), what.end());
      a.insert(a.end(), {"--timeout", "30"});
      return a;
    };
    ASSERT_EQ(run(cmd({"stand"}), "stand", &out, std::chrono::seconds(40)), 0) << out;
    ASSERT_EQ(run(cmd({"walk", "--background", "--for", "60"}), "walk", &out, std::chrono::seconds(40)), 0) << out;
    std::vector<std::string> viz{HEXAPOD_CYCLONE_VIZ, "--joint-names", joint_names_csv(), "--namespace",
                                 robot.ros_namespace, "--min-motion-deg", "2", "--timeout", "40"};
    viz.insert(viz.end(), viz_args.begin(), viz_args.end());
    const int rc = run(viz, "viz", &out, std::chrono::seconds(60));
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("hexapod_cyclone_viz: OK"), std::string::npos) << out;
  }
};

TEST_F(StatePublisherTest, RVizSeesTheSimulatedRobotWalkUpASlopeWithItsMarkers) {
  RobotOptions o;
  o.profile = "hexapod_participant_loopback_many";
  o.backend = {"--backend", "sim", "--slope-deg", "10"};
  RobotProcesses robot(o);
  Child publisher(service_args("hexapod_state_publisher", o), dds::test::temp_path("state_publisher.err"));
  walk_and_check(o, {});
  EXPECT_TRUE(robot.running()) << robot.logs();
  // SIGTERM while publishing: gone within one period plus the participant's teardown.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(publisher.terminate(std::chrono::seconds(3)), 0) << publisher.stderr_text();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

// Frames follow the namespace ("fleet/r2/base_link"), so two robots' trees never collide.
TEST_F(StatePublisherTest, FramesArePrefixedWithTheRobotsNamespace) {
  RobotOptions o;
  o.profile = "hexapod_participant_loopback_many";
  o.ros_namespace = "fleet/r2";
  RobotProcesses robot(o);
  Child publisher(service_args("hexapod_state_publisher", o), dds::test::temp_path("state_publisher.err"));
  walk_and_check(o, {"--frame-prefix", "fleet/r2/"});
}

TEST_F(StatePublisherTest, RefusesABadFramePrefixWithAClearMessage) {
  std::string out;
  EXPECT_EQ(run({bin("hexapod_state_publisher"), "--frame-prefix", "r 1"}, "bad", &out, std::chrono::seconds(10)), 64);
  EXPECT_NE(out.find("--frame-prefix"), std::string::npos) << out;
}

}  // namespace
}  // namespace hexapod::interop_test
