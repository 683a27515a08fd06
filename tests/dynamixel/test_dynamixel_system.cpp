// System test of the real robot's stack without the robot: hexapod_servo_emulator and
// hexapod_imu_emulator on pseudo-terminals, the unmodified hexapod_gateway --backend dynamixel
// on their /dev/pts paths, hexapod_control and hexapod_cmd over Fast DDS (loopback profile, a
// random domain). What reached the virtual servos is read back from the emulator's --log.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "hexapod/core/kinematics.hpp"
#include "system_fixture.hpp"
#include "wait.hpp"

namespace hexapod::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace topics = dds::topics;
namespace profiles = dds::profiles;

constexpr double kDeg = M_PI / 180.0;

// Datasheet conversion (RX-28/RX-64 e-manual: 0..1023 over 300 deg, 512 at the centre) of
// config/robot.yaml's limits, written out here instead of calling the backend's own.
std::pair<double, double> limits_in_units(const JointSpec& j) {
  const auto units = [&](double q) { return 512.0 + (j.direction * q + j.zero_offset) / kDeg * 1023.0 / 300.0; };
  const double a = units(j.lower), b = units(j.upper);
  return {std::min(a, b), std::max(a, b)};
}

// Height of each foot above its standing height (m), from the goals of one SYNC_WRITE.
std::array<double, kLegs> foot_lifts(const RobotModel& model, const SyncLine& line) {
  std::map<int, int> by_id(line.values.begin(), line.values.end());
  JointVector q{};
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = model.joint(k);
    const double servo_angle = (by_id.at(j.servo_id) - 512.0) * 300.0 / 1023.0 * kDeg;
    q[k] = j.direction * (servo_angle - j.zero_offset);
  }
  std::array<double, kLegs> lift{};
  for (std::size_t i = 0; i < kLegs; ++i)
    lift[i] = foot_position(model.legs[i], leg_angles(q, i)).z() - neutral_foot(model, i).z();
  return lift;
}

std::vector<SyncLine> goal_lines(const std::string& log_path) {
  auto all = read_sync_log(log_path);
  std::vector<SyncLine> goals;
  std::copy_if(all.begin(), all.end(), std::back_inserter(goals), [](const SyncLine& l) { return l.address == 30; });
  return goals;
}

class DynamixelSystem : public SystemFixture {};

TEST_F(DynamixelSystem, WalkingSendsTripodGoalsWithinTheJointLimitsToTheVirtualServos) {
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot());
  constexpr double kHeight = 0.03;
  std::size_t first = 0;
  std::vector<SyncLine> walking;
  // A loaded CI machine can stall the emulator past the joint-state deadline, which holds the
  // gait (a sensor fault, GaitState says so): such a window is walked once more.
  for (int attempt = 0; attempt < 3; ++attempt) {
    ASSERT_EQ(stand_when_ready(), 0);
    ASSERT_TRUE(joints_at_rest()) << gateway_output();  // the rate-limited stand-up from q = 0
    ASSERT_EQ(cmd({"walk", "--for", "600", "--background", "--controller", "none", "--gait-period", "1.6", "--step-height", "0.03"}), 0);
    first = goal_lines(servo_log()).size();
    hexapod_msgs::msg::GaitState g;
    std::string fault;
    for (const auto end = Clock::now() + milliseconds(5200); Clock::now() < end; std::this_thread::sleep_for(milliseconds(10)))
      while (gait.take_latest(g))
        if (g.fault()) fault = g.fault_reason();
    walking = goal_lines(servo_log());
    ASSERT_EQ(cmd({"stop"}), 0);
    if (fault.empty()) break;
    std::printf("note: %s while walking; walking again\n", fault.c_str());
    walking.clear();
  }
  ASSERT_FALSE(walking.empty()) << "the gait was held in every attempt";

  // The backend's bus metrics and the gateway's cycle time are on /diagnostics.
  // The newest array of the gateway's: the control service publishes its own status too.
  diagnostic_msgs::msg::DiagnosticArray d;
  std::vector<dds::Sample<diagnostic_msgs::msg::DiagnosticArray>> arrays;
  diagnostics.take_all(arrays);
  bool have = false;
  for (const auto& a : arrays)
    if (!a.data.status().empty() && a.data.status()[0].name().rfind("hexapod/gateway", 0) == 0) {
      d = a.data;
      have = true;
    }
  ASSERT_TRUE(have);
  const auto value = [&](const std::string& item, const std::string& key) {
    // ROS "node: item" names in the robot's namespace (default "hexapod"); the gateway's own is the node.
    const std::string name = item == "gateway" ? "hexapod/gateway" : "hexapod/gateway: " + item;
    for (const auto& st : d.status())
      if (st.name() == name)
        for (const auto& kv : st.values())
          if (kv.key() == key) return std::stod(kv.value());
    ADD_FAILURE() << "no " << key << " in diagnostics item " << item;
    return -1.0;
  };
  EXPECT_GT(value("bus", "bus_time_last_ms"), 0.0);
  // One cycle at least: 18 READ_DATA (8 bytes) and a SYNC_WRITE of 18 words (8 + 18 x 3 bytes).
  EXPECT_GE(value("bus", "tx_bytes_last"), 18 * 8 + 8 + 18 * 3);
  EXPECT_GE(value("bus", "rx_bytes_last"), 18 * 10);  // status packets with 4 parameters
  EXPECT_GT(value("gateway", "cycles"), 100.0);
  EXPECT_GT(value("gateway", "cycle_work_mean_ms"), 0.0);
  std::printf("measured: bus time last %.2f ms, mean %.2f ms, max %.2f ms; period mean %.2f ms; %.0f bytes per cycle "
              "(%.0f out, %.0f back); gateway work mean %.2f ms, p99 %.2f ms, %.0f overruns in %.0f cycles\n",
              value("bus", "bus_time_last_ms"), value("bus", "bus_time_mean_ms"), value("bus", "bus_time_max_ms"),
              value("bus", "period_mean_ms"), value("bus", "bytes_per_cycle"), value("bus", "tx_bytes_last"),
              value("bus", "rx_bytes_last"), value("gateway", "cycle_work_mean_ms"), value("gateway", "cycle_work_p99_ms"),
              value("gateway", "overruns"), value("gateway", "cycles"));

  ASSERT_EQ(gateway_->wait(milliseconds(0)), std::nullopt) << gateway_output();
  gateway_->signal(SIGTERM);
  ASSERT_EQ(gateway_->wait(std::chrono::seconds(10)).value_or(-1), 0) << gateway_output();

  // Every goal that ever reached a servo, shutdown included, lies within the joint limits.
  const auto all = goal_lines(servo_log());
  ASSERT_GT(all.size(), walking.size());
  for (const auto& line : all) {
    ASSERT_EQ(line.values.size(), kJoints);
    for (std::size_t k = 0; k < kJoints; ++k) {
      const JointSpec& j = model_.joint(k);
      const auto [lo, hi] = limits_in_units(j);
      const auto it = std::find_if(line.values.begin(), line.values.end(), [&](auto& v) { return v.first == j.servo_id; });
      ASSERT_NE(it, line.values.end()) << j.name;
      EXPECT_GE(it->second, std::floor(lo)) << j.name;
      EXPECT_LE(it->second, std::ceil(hi)) << j.name;
    }
  }

  // While walking: 25 Hz goals that change, and the tripod's lift sequence of Section 3.1:
  // set A lifts in step 4 and again in step 2, set B in step 3, never both at once.
  ASSERT_GT(walking.size(), first + 80);  // 25 Hz for 5.2 s, minus a loaded machine's hiccups
  std::map<int, std::set<int>> distinct;
  std::vector<char> episodes;  // 'A' or 'B' each time a set leaves the ground
  char lifted = 0;
  for (std::size_t n = first; n < walking.size(); ++n) {
    for (const auto& [id, v] : walking[n].values) distinct[id].insert(v);
    const auto lift = foot_lifts(model_, walking[n]);
    double a_max = 0.0, b_max = 0.0, a_min = 1.0, b_min = 1.0;
    for (std::size_t i = 0; i < kLegs; ++i) {
      double& mx = model_.in_set_a(i) ? a_max : b_max;
      double& mn = model_.in_set_a(i) ? a_min : b_min;
      mx = std::max(mx, lift[i]);
      mn = std::min(mn, lift[i]);
    }
    EXPECT_LT(a_max - a_min, 0.005) << "the legs of set A lift together (line " << n << ")";
    EXPECT_LT(b_max - b_min, 0.005) << "the legs of set B lift together (line " << n << ")";
    // 0.7 h: the swing lift h sin(pi tau) stays below it for 0.2 s between set A's two swings.
    const bool a_up = a_max > 0.7 * kHeight, b_up = b_max > 0.7 * kHeight;
    EXPECT_FALSE(a_up && b_up) << "both tripods in the air at line " << n;
    const char now = a_up ? 'A' : b_up ? 'B' : 0;
    if (now != 0 && now != lifted) episodes.push_back(now);
    if (now != 0 || lifted != 0) lifted = now;
  }
  for (const auto& [id, values] : distinct) EXPECT_GE(values.size(), 5u) << "servo " << id << " goals do not follow the gait";
  const std::string seq(episodes.begin(), episodes.end());
  const auto b = seq.find('B');
  ASSERT_NE(b, std::string::npos) << seq;
  EXPECT_GE(std::count(seq.begin(), seq.end(), 'B'), 3) << seq;  // 3.25 cycles of 1.6 s
  for (std::size_t k = b; k < seq.size(); ++k)
    EXPECT_EQ(seq[k], (k - b) % 3 == 0 ? 'B' : 'A') << "lift sequence " << seq;
}

TEST_F(DynamixelSystem, TheGatewayWritesRobotYamlsServoControlWithItsOverridesAtStartUp) {
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  // robot.yaml holds the manual's values; the flags override slope and punch for both types.
  start_gateway({"--compliance-slope", "16", "--punch", "64"});
  auto writes = wait_for_write_log(servo_log(), 3 * kJoints, 10000);
  ASSERT_EQ(writes.size(), kJoints) << gateway_output();
  for (std::size_t k = 0; k < kJoints; ++k) {
    const JointSpec& j = model_.joint(k);
    EXPECT_EQ(writes[j.servo_id], (std::vector<std::string>{"26 1 1 16 16", "34 255 3", "48 64 0"})) << j.name;
  }
}

TEST_F(DynamixelSystem, TheImuEmulatorsAttitudeReachesTheImuTopicBesideTheJointStates) {
  auto imu = ctx_->create_reader<sensor_msgs::msg::Imu>(topics::kImu, profiles::kSensorStream.reader);
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot({}, {"--roll", "3", "--pitch", "-6"}, /*control=*/false));
  sensor_msgs::msg::Imu m;
  sensor_msgs::msg::JointState s;
  const auto end = Clock::now() + std::chrono::seconds(10);
  bool have_imu = false, have_js = false;
  while (!(have_imu && have_js) && Clock::now() < end) {
    have_imu = have_imu || (imu.take_latest(m) && m.orientation_covariance()[0] != -1.0);
    have_js = have_js || js.take_latest(s);
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(have_js) << gateway_output();
  ASSERT_TRUE(have_imu) << gateway_output();
  ASSERT_EQ(s.name().size(), kJoints);
  EXPECT_EQ(s.name()[13], model_.joint(13).name);
  // Eq. 7's R_p = Rz(phi) Ry(beta) Rx(gamma) from the quaternion, worked out here.
  const double w = m.orientation().w(), x = m.orientation().x(), y = m.orientation().y(), z = m.orientation().z();
  const double gamma = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double beta = std::asin(2.0 * (w * y - z * x));
  EXPECT_NEAR(gamma / kDeg, 3.0, 0.1);
  EXPECT_NEAR(beta / kDeg, -6.0, 0.1);
}

TEST_F(DynamixelSystem, ASilentServoAtStartUpStopsTheGatewayNamingTheJoint) {
  ASSERT_NO_FATAL_FAILURE(start_emulators({"--silent", "14"}));
  start_gateway();
  const auto rc = gateway_->wait(std::chrono::seconds(15));
  ASSERT_TRUE(rc.has_value()) << "gateway still running with servo 14 silent";
  EXPECT_EQ(*rc, 3) << gateway_output();  // kExitHardware
  EXPECT_NE(gateway_output().find("FR2_femur (id 14)"), std::string::npos) << gateway_output();
  // Torque was never enabled: no WRITE of register 24 and no SYNC_WRITE reached the servos.
  EXPECT_TRUE(read_sync_log(servo_log()).empty());
}

TEST_F(DynamixelSystem, AllowPartialRunsWithoutTheSilentServoAndReportsIt) {
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  ASSERT_NO_FATAL_FAILURE(start_emulators({"--silent", "14"}));
  start_gateway({"--allow-partial", "--at-start", "hold"});  // hold: goals (where the joints are) without a control service
  std::string message;
  const auto end = Clock::now() + std::chrono::seconds(10);
  diagnostic_msgs::msg::DiagnosticArray d;
  while (message.empty() && Clock::now() < end) {
    if (diagnostics.take_latest(d))
      for (const auto& st : d.status())
        if (st.name() == "hexapod/gateway: servo FR2_femur" && st.level() == 2) message = st.message();
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_EQ(message, "did not answer the start-up ping");
  ASSERT_EQ(gateway_->wait(milliseconds(0)), std::nullopt) << gateway_output();
  const auto goals = wait_for_sync_log(servo_log(), 20, 5000);
  ASSERT_GE(goals.size(), 20u);
  for (const auto& v : goals.back().values) EXPECT_NE(v.first, 14);
  EXPECT_EQ(goals.back().values.size(), kJoints - 1);
}

TEST_F(DynamixelSystem, KillingTheServoBusStopsTheGatewayWithTheHardwareExitCode) {
  auto js = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  ASSERT_NO_FATAL_FAILURE(start_robot({}, {}, /*control=*/false));
  sensor_msgs::msg::JointState s;
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (!js.take_latest(s) && Clock::now() < end) std::this_thread::sleep_for(milliseconds(10));
  ASSERT_EQ(s.name().size(), kJoints) << gateway_output();
  const auto killed = Clock::now();
  servos_->kill_now();
  const auto rc = gateway_->wait(std::chrono::seconds(5));
  const double took = std::chrono::duration<double>(Clock::now() - killed).count();
  ASSERT_TRUE(rc.has_value()) << "gateway still running 5 s after its bus vanished";
  EXPECT_EQ(*rc, 3) << gateway_output();
  EXPECT_LT(took, 1.0) << "the gateway took " << took << " s to notice";
  std::printf("measured: gateway exited %.0f ms after the servo bus vanished\n", 1e3 * took);
  EXPECT_NE(gateway_output().find("closed"), std::string::npos) << gateway_output();
}

TEST_F(DynamixelSystem, AnOverloadWhileWalkingHoldsTheGoalsAndFaultsTheGaitNamingTheJoint) {
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  // Servo 14 (FR2_femur) reports overload from 7 s to 11 s after the emulator started.
  constexpr double kFaultFrom = 7.0, kFaultUntil = 11.0;
  const auto t0 = Clock::now();  // before the emulator's start: since() >= the emulator's clock
  ASSERT_NO_FATAL_FAILURE(start_robot({"--error", "14:0x20", "--error-after", "7", "--error-until", "11"}));
  const auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_EQ(cmd({"walk", "--for", "600", "--background", "--controller", "none"}), 0);
  ASSERT_LT(since(), kFaultFrom - 1.0) << "start-up too slow for this test's schedule";

  // Walking until the fault. A loaded CI machine can delay the emulator past the joint-state
  // deadline, which holds the gait too (a sensor fault): walk again then, as an operator would.
  std::set<std::uint8_t> phases_before;
  std::string reason;
  hexapod_msgs::msg::GaitState g;
  while (reason.find("hardware fault") == std::string::npos && since() < kFaultUntil) {
    while (gait.take_latest(g)) {
      if (g.fault()) reason = g.fault_reason();
      else if (since() > kFaultFrom - 1.6) phases_before.insert(g.phase());  // the last gait cycle before it
    }
    if (!reason.empty() && reason.find("hardware fault") == std::string::npos && since() < kFaultFrom - 1.0) {
      std::printf("note: %s at %.1f s; walking again\n", reason.c_str(), since());
      if (cmd({"stand", "--controller", "none"}) == 0) cmd({"walk", "--for", "600", "--background", "--controller", "none"});
      reason.clear();
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_TRUE(phases_before.count(3) == 1 && phases_before.count(4) == 1) << "was not walking in the cycle before the fault";
  EXPECT_NE(reason.find("FR2_femur"), std::string::npos) << reason;
  EXPECT_NE(reason.find("overload"), std::string::npos) << reason;
  EXPECT_EQ(g.phase(), 5) << "gait not in its fault hold";  // GaitPhase::kHold
  std::string why;
  EXPECT_NE(cmd({"walk", "--controller", "none"}, &why), 0) << "walk accepted during the fault";
  EXPECT_NE(why.find("hardware fault"), std::string::npos) << why;

  // After the fault: walking is accepted again, and walked for one gait cycle (1.6 s).
  while (since() < kFaultUntil + 1.5) std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(cmd({"stand", "--controller", "none"}, &why), 0) << why;
  EXPECT_EQ(cmd({"walk", "--for", "600", "--background", "--controller", "none"}, &why), 0) << why;
  // Walked until the goals follow the walk again: 10 distinct goals past the fault (the check at
  // the end), about a gait cycle (1.6 s); the servo log read again until then.
  std::vector<std::pair<double, SyncLine>> lines;
  EXPECT_TRUE(wait_until(
      [&] {
        lines = read_sync_log_timed(servo_log());
        const SyncLine* first_held = nullptr;
        std::set<std::vector<std::pair<int, int>>> moved;
        for (const auto& [t, line] : lines) {
          if (line.address != 30) continue;
          if (first_held == nullptr && t > kFaultFrom + 0.2 && t < kFaultUntil) first_held = &line;
          if (first_held != nullptr && t > kFaultUntil + 0.5 && line.values != first_held->values) moved.insert(line.values);
        }
        return moved.size() >= 10;
      },
      std::chrono::seconds(10), milliseconds(50)))
      << "the goals did not follow the walk again within 10 s (checked below)";

  // The gateway held one goal from just after the fault began until it cleared.
  std::vector<const SyncLine*> held;
  for (const auto& [t, line] : lines)
    if (line.address == 30 && t > kFaultFrom + 0.2 && t < kFaultUntil) held.push_back(&line);
  ASSERT_GT(held.size(), 50u);  // 25 Hz for 3.8 s, minus a loaded machine's hiccups
  for (const SyncLine* l : held) EXPECT_EQ(l->values, held.front()->values) << "goal moved during the fault";
  // Afterwards the goals follow the walk again. Not one sample: the held goal can be the standing
  // pose itself (a fault in the first ticks of step 2, where every foot passes through it), which
  // is also where stand puts the legs before the walk's first goal reaches the bus.
  std::set<std::vector<std::pair<int, int>>> after_fault;
  for (const auto& [t, line] : lines)
    if (line.address == 30 && t > kFaultUntil + 0.5 && line.values != held.front()->values) after_fault.insert(line.values);
  EXPECT_GE(after_fault.size(), 10u) << "goals did not move again after the fault cleared";
}

}  // namespace
}  // namespace hexapod::test
