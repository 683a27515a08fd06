// Two robots on one domain, namespaces robot1 and robot2 (gateway --backend loopback + control
// each): every joint command on /robotN/joint_commands answers a /robotN/joint_states sample and
// never one of the other robot, a walk sent to robot1 leaves robot2 standing, and a monitor per
// namespace sees only its own robot (one writer per topic, its robot's gait). On the shared
// /diagnostics, each gateway's statuses carry its namespace ("r1/gateway", "r2/gateway: sim"), and
// an overturned robot r2 (sim) never holds the control of robot r1 (loopback, walking).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/profiles.hpp"
#include "robot_processes.hpp"
#include "settle.hpp"

namespace hexapod::interop_test {
namespace {

using Clock = std::chrono::steady_clock;
namespace profiles = dds::profiles;

// Nine participants at a time (two gateways, two controls, two monitors, hexapod_cmd, the test);
// the _many profile is now the plain loopback profile under its old name (docs/scale.md).
constexpr const char* kProfile = "hexapod_participant_loopback_many";

std::uint64_t ns_of(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::uint64_t>(t.sec()) * 1000000000ull + t.nanosec();
}

// Runs a short-lived tool (hexapod_cmd, hexapod_monitor) in namespace ns; exit code, stdout in *out.
int run(const std::string& exe, const std::string& ns, std::vector<std::string> args, std::string* out = nullptr) {
  RobotOptions o;
  o.ros_namespace = ns;
  o.profile = kProfile;
  auto argv = service_args(exe, o);
  argv.insert(argv.begin() + 1, args.begin(), args.end());
  Child c(argv, dds::test::temp_path(exe + ns + ".err"), dds::test::temp_path(exe + ns + ".out"));
  const auto rc = c.wait(std::chrono::seconds(30));
  if (out != nullptr) *out = c.stdout_text() + c.stderr_text();
  return rc.value_or(-1);
}

// What one robot's topics carried during the observation window, seen by the test's participant.
struct RobotView {
  RobotView(dds::Context& ctx, const std::string& ns)
      : states(ctx.create_reader<sensor_msgs::msg::JointState>("/" + ns + "/joint_states", profiles::kSensorStream.reader)),
        commands(ctx.create_reader<hexapod_msgs::msg::JointCommand>("/" + ns + "/joint_commands", profiles::kCommandStream.reader)),
        gait(ctx.create_reader<hexapod_msgs::msg::GaitState>("/" + ns + "/gait_state", profiles::kState.reader)) {}
  void poll() {
    sensor_msgs::msg::JointState s;
    while (states.take_latest(s)) {
      state_stamps.insert(ns_of(s.header().stamp()));
      if (first_position.empty()) first_position = s.position();
      for (std::size_t k = 0; k < s.position().size() && k < first_position.size(); ++k)
        max_joint_motion = std::max(max_joint_motion, std::abs(s.position()[k] - first_position[k]));
    }
    hexapod_msgs::msg::JointCommand c;
    while (commands.take_latest(c)) answered.push_back(ns_of(c.state_stamp()));
    hexapod_msgs::msg::GaitState g;
    while (gait.take_latest(g)) phases.insert(g.phase());
  }
  dds::Reader<sensor_msgs::msg::JointState> states;
  dds::Reader<hexapod_msgs::msg::JointCommand> commands;
  dds::Reader<hexapod_msgs::msg::GaitState> gait;
  std::set<std::uint64_t> state_stamps;
  std::vector<std::uint64_t> answered;  // state_stamp of every command
  std::vector<double> first_position;
  double max_joint_motion = 0.0;  // rad, largest change of any joint since the first sample
  std::set<std::uint8_t> phases;
};

// Waits until robot ns's joints are at rest (its stand-up done): 0.2 mrad for 300 ms, at most 15 s.
bool still(dds::Context& ctx, const std::string& ns) {
  auto states = ctx.create_reader<sensor_msgs::msg::JointState>("/" + ns + "/joint_states", profiles::kSensorStream.reader);
  return hexapod::test::wait_until_joints_still<sensor_msgs::msg::JointState>(states, 2e-4, std::chrono::milliseconds(300),
                                                                              std::chrono::seconds(15));
}

std::size_t count_in(const std::vector<std::uint64_t>& stamps, const std::set<std::uint64_t>& set) {
  std::size_t n = 0;
  for (auto s : stamps) n += set.count(s);
  return n;
}

// The last complete view a monitor printed: a JSON object with its topics and gait state.
nlohmann::json last_json(const std::string& out) {
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    const auto j = nlohmann::json::parse(*it, nullptr, false);
    if (j.is_object() && j.contains("topics") && j.contains("gait")) return j;
  }
  ADD_FAILURE() << "no monitor view with topics and gait state in:\n" << out;
  return nlohmann::json::object({{"namespace", ""}, {"gait", {{"phase", ""}}}, {"topics", nlohmann::json::object()}});
}

Child monitor(const std::string& ns) {
  RobotOptions o;
  o.ros_namespace = ns;
  o.profile = kProfile;
  auto argv = service_args("hexapod_monitor", o);
  // 6 s: many participant announcement periods (250 ms in the profiles), so a discovery packet
  // lost on a loaded machine is repeated before the monitor ends.
  argv.insert(argv.end(), {"--json", "--duration", "6", "--refresh", "0.5"});
  return Child(argv, dds::test::temp_path("monitor_" + ns + ".err"), dds::test::temp_path("monitor_" + ns + ".out"));
}

TEST(MultiRobot, EachControlCommandsOnlyItsOwnGatewayAndEachMonitorSeesOnlyItsRobot) {
  setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
  RobotOptions o1, o2;
  o1.ros_namespace = "robot1";
  o2.ros_namespace = "robot2";
  o1.profile = o2.profile = kProfile;
  RobotProcesses robot1(o1), robot2(o2);
  ASSERT_EQ(run("hexapod_cmd", "robot1", {"stand"}), 0);
  ASSERT_EQ(run("hexapod_cmd", "robot2", {"stand"}), 0);

  dds::ContextOptions co;
  co.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  co.participant_profile = kProfile;
  dds::Context ctx(co);
  // Both settle in their stance: robot2 must be at rest before it is watched.
  ASSERT_TRUE(still(ctx, "robot1")) << robot1.logs();
  ASSERT_TRUE(still(ctx, "robot2")) << robot2.logs();
  RobotView view1(ctx, "robot1"), view2(ctx, "robot2");
  ASSERT_EQ(run("hexapod_cmd", "robot1", {"walk", "--for", "600", "--background", "--gait-period", "0.8"}), 0);
  Child monitor1 = monitor("robot1");
  Child monitor2 = monitor("robot2");
  const auto end = Clock::now() + std::chrono::seconds(3);
  while (Clock::now() < end) {
    view1.poll();
    view2.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(robot1.running()) << robot1.logs();
  ASSERT_TRUE(robot2.running()) << robot2.logs();

  // Commands answer their own robot's states only. The test polls keep-last-1 readers, so on a
  // loaded machine it misses some states that control did get: at least half of the commands must
  // answer a state the test saw of their own robot, and none one of the other robot's.
  for (auto [own, other] : {std::pair{&view1, &view2}, std::pair{&view2, &view1}}) {
    ASSERT_GT(own->answered.size(), 100u);  // 50 Hz for 3 s, minus start-up
    EXPECT_EQ(count_in(own->answered, other->state_stamps), 0u);
    EXPECT_GE(count_in(own->answered, own->state_stamps), own->answered.size() / 2);
  }
  // robot1 walks, robot2 keeps standing still.
  for (int step : {2, 3, 4}) EXPECT_EQ(view1.phases.count(static_cast<std::uint8_t>(step)), 1u) << step;
  EXPECT_GT(view1.max_joint_motion, 0.05);
  EXPECT_EQ(view2.phases, std::set<std::uint8_t>{1});
  EXPECT_LT(view2.max_joint_motion, 1e-3);

  ASSERT_EQ(monitor1.wait(std::chrono::seconds(15)).value_or(-1), 0) << monitor1.stderr_text();
  ASSERT_EQ(monitor2.wait(std::chrono::seconds(15)).value_or(-1), 0) << monitor2.stderr_text();
  auto j1 = last_json(monitor1.stdout_text()), j2 = last_json(monitor2.stdout_text());
  EXPECT_EQ(j1["namespace"], "robot1");
  EXPECT_EQ(j2["namespace"], "robot2");
  // robot1's monitor saw robot1 walk: its cycles, and at the end either a walking step or, on a
  // machine loaded by parallel tests, the documented hold of a starved loop. Seen once in about 20
  // runs beside other process tests under -j2: robot1's gateway published at 30 Hz in that window
  // (its monitor's count), so its control held on the 3.5-period deadline, as it must; the
  // isolation this test is about held. robot2's monitor saw robot2 stand, never walk.
  const std::string phase1 = j1["gait"]["phase"];
  EXPECT_GT(j1["gait"]["cycles"].get<int>(), 0) << j1.dump();
  EXPECT_TRUE((phase1.find("step") != std::string::npos && phase1 != "step1-stand") ||
              (phase1 == "hold" && std::string(j1["gait"]["fault_reason"]).find("missed their deadline") != std::string::npos))
      << j1.dump();
  EXPECT_EQ(j2["gait"]["phase"], "step1-stand") << j2.dump();
  EXPECT_EQ(j2["gait"]["cycles"].get<int>(), 0) << j2.dump();
  for (auto* j : {&j1, &j2}) {
    for (const char* topic : {"joint_states", "imu", "joint_commands", "stability", "gait_state"}) {
      EXPECT_EQ((*j)["topics"][topic]["matched"], 1) << (*j)["namespace"] << " " << topic;  // its own robot's writer only
      EXPECT_GT((*j)["topics"][topic]["count"].get<int>(), 0) << (*j)["namespace"] << " " << topic;
    }
  }
}

// r2 on the simulator with an overturn threshold of 0.001 deg: overturned (a latched fault) as soon
// as its body tilts at all, so its gateway's /diagnostics status stays at ERROR. r1 walks on the
// loopback backend meanwhile. Before the statuses carried the namespace, r1's control took r2's
// "gateway" ERROR for its own and held, flipping between fault and cleared as the two alternated.
TEST(MultiRobot, AnOverturnedRobotNeverHoldsTheOtherRobotsControl) {
  setenv("ROS_DOMAIN_ID", std::to_string(dds::test::random_domain()).c_str(), 1);
  RobotOptions o1, o2;
  o1.ros_namespace = "r1";
  o2.ros_namespace = "r2";
  o1.profile = o2.profile = kProfile;
  o2.backend = {"--backend", "sim", "--overturn-deg", "0.001"};
  RobotProcesses r1(o1), r2(o2);

  dds::ContextOptions co;
  co.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  co.participant_profile = kProfile;
  dds::Context ctx(co);
  auto gait1 = ctx.create_reader<hexapod_msgs::msg::GaitState>("/r1/gait_state", profiles::kState.reader);
  auto gait2 = ctx.create_reader<hexapod_msgs::msg::GaitState>("/r2/gait_state", profiles::kState.reader);
  auto diag = ctx.create_reader<diagnostic_msgs::msg::DiagnosticArray>("/diagnostics", profiles::kDiagnostics.reader);
  std::set<std::uint8_t> phases1;
  std::vector<std::string> faults1;  // every fault r1's control reported
  bool r2_faulted = false;
  std::map<std::string, std::pair<int, std::string>> statuses;  // name -> level, hardware_id
  std::vector<dds::Sample<diagnostic_msgs::msg::DiagnosticArray>> arrays;
  auto poll = [&] {
    hexapod_msgs::msg::GaitState g;
    while (gait1.take_latest(g)) {
      phases1.insert(g.phase());
      if (g.fault()) faults1.push_back(g.fault_reason());
    }
    while (gait2.take_latest(g)) r2_faulted = r2_faulted || g.fault();
    arrays.clear();
    diag.take_all(arrays);
    for (const auto& a : arrays)
      for (const auto& st : a.data.status()) statuses[st.name()] = {st.level(), st.hardware_id()};
  };
  // r2's fault first, so that it is there for the whole walk of r1.
  for (auto end = Clock::now() + std::chrono::seconds(15); !r2_faulted && Clock::now() < end;) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(r2_faulted) << "r2 never reported its overturn\n" << r2.logs();
  ASSERT_EQ(run("hexapod_cmd", "r1", {"stand"}), 0);
  ASSERT_TRUE(still(ctx, "r1")) << r1.logs();  // the stand's motion, then walk
  std::string out;
  ASSERT_EQ(run("hexapod_cmd", "r1", {"walk", "--for", "600", "--background", "--gait-period", "0.8"}, &out), 0) << out;
  Child monitor1 = monitor("r1");
  Child monitor2 = monitor("r2");
  // 4 s: four of r2's once-a-second ERROR statuses, each of which held r1 before.
  for (auto end = Clock::now() + std::chrono::seconds(4); Clock::now() < end;) {
    poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(r1.running()) << r1.logs();
  ASSERT_TRUE(r2.running()) << r2.logs();
  // The claim: r2's status never holds r1. A hold of r1's own making (its joint states late on a
  // loaded host: "joint states missed their deadline", seen once under ctest -j2 beside the
  // Dynamixel system tests) is the policy working, not cross-talk; it is printed, not failed on.
  for (const auto& f : faults1) {
    EXPECT_EQ(f.rfind("gateway:", 0), std::string::npos) << "r1 held on a gateway status: " << f;
    EXPECT_EQ(f.find("r2"), std::string::npos) << "r1 held naming r2: " << f;
    if (f.rfind("gateway:", 0) != 0) std::printf("r1 held on its own sensor data (not cross-talk): %s\n", f.c_str());
  }
  for (int step : {2, 3, 4}) EXPECT_EQ(phases1.count(static_cast<std::uint8_t>(step)), 1u) << step;

  // The statuses carry their robot's namespace ("node: item"), hardware ids too.
  ASSERT_EQ(statuses.count("r1/gateway"), 1u);
  ASSERT_EQ(statuses.count("r2/gateway"), 1u);
  EXPECT_EQ(statuses["r2/gateway"].first, 2);  // ERROR
  EXPECT_LT(statuses["r1/gateway"].first, 2);
  EXPECT_EQ(statuses.count("r2/gateway: sim"), 1u);
  EXPECT_EQ(statuses["r1/gateway"].second, "r1: loopback");
  EXPECT_EQ(statuses["r2/gateway"].second.rfind("r2: ", 0), 0u) << statuses["r2/gateway"].second;
  EXPECT_EQ(statuses.count("gateway"), 0u);

  // Each monitor shows its own robot's errors, by their full names, and not the other's.
  ASSERT_EQ(monitor1.wait(std::chrono::seconds(15)).value_or(-1), 0) << monitor1.stderr_text();
  ASSERT_EQ(monitor2.wait(std::chrono::seconds(15)).value_or(-1), 0) << monitor2.stderr_text();
  const auto j1 = last_json(monitor1.stdout_text()), j2 = last_json(monitor2.stdout_text());
  EXPECT_EQ(j1["diagnostics_errors"], "");
  const std::string e2 = j2["diagnostics_errors"];
  EXPECT_NE(e2.find("r2/gateway: hardware fault"), std::string::npos) << e2;
  EXPECT_NE(e2.find("r2/gateway: sim: overturned"), std::string::npos) << e2;
  EXPECT_EQ(e2.find("r1/"), std::string::npos) << e2;
}

}  // namespace
}  // namespace hexapod::interop_test
