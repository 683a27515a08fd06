// DDS-Security end to end: hexapod_gateway (loopback) and hexapod_control run as real processes
// with --secure on a domain of their own; outsiders try to read and command them.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/core/model.hpp"
#include "security_pki.hpp"

namespace hexapod::dds::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;
using hexapod_msgs::msg::GaitCommand;
using hexapod_msgs::msg::GaitState;
using hexapod_msgs::msg::StabilityState;
using sensor_msgs::msg::JointState;

std::string bin(const char* name) { return std::string(HEXAPOD_BIN_DIR) + "/" + name; }

std::vector<std::string> common_args(const char* exe, const std::string& secure, const std::string& identity = "") {
  std::vector<std::string> a{bin(exe), "--profile", "hexapod_participant_loopback", "--log-level", "warn"};
  if (!secure.empty()) a.insert(a.end(), {"--secure", secure});
  if (!identity.empty()) a.insert(a.end(), {"--identity", identity});
  return a;
}

// hexapod_cmd COMMAND with the given PKI and identity; stand/walk as the system tests send them.
RunResult cmd(const std::string& command, const std::string& secure, const std::string& identity = "",
              double timeout_s = 15.0) {
  auto a = common_args("hexapod_cmd", secure, identity);
  a.insert(a.begin() + 1, command);
  a.insert(a.end(), {"--controller", "linear-small", "--gait-period", "0.8", "--timeout", std::to_string(timeout_s)});
  if (command == "walk") a.insert(a.end(), {"--for", "600", "--background"});  // renewed until the robot stops
  return run(a, milliseconds(static_cast<int>(timeout_s * 1000) + 15000));
}

class SecureRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(random_domain()).c_str(), 1);
    good_ = Pki::instance().good();
  }

  // Gateway and control secured with the good PKI, and a secured watcher (the monitor identity)
  // that has seen joint states flow, so that "nothing received" below is not "not started yet".
  void start_robot(const char* backend = "loopback") {
    auto g = common_args("hexapod_gateway", good_);
    g.insert(g.end(), {"--backend", backend, "--safe-timeout", "0.5"});
    gateway_ = std::make_unique<Child>(g, temp_path("gateway.err"), temp_path("gateway.out"));
    auto c = common_args("hexapod_control", good_);
    c[4] = control_level_;  // "--log-level" <level>
    control_ = std::make_unique<Child>(c, temp_path("control.err"), temp_path("control.out"));
    watcher_ = std::make_unique<Context>(loopback_options(good_, "monitor"));
    watch_states_ = std::make_unique<Reader<JointState>>(
        watcher_->create_reader<JointState>(topics::kJointStates, profiles::kSensorStream.reader));
    watch_stability_ = std::make_unique<Reader<StabilityState>>(
        watcher_->create_reader<StabilityState>(topics::kStability, profiles::kState.reader));
    JointState js;
    StabilityState s;
    bool states = false, stability = false;
    const auto end = Clock::now() + seconds(30);
    while (!(states && stability) && Clock::now() < end) {
      states = watch_states_->take_latest(js) || states;
      stability = watch_stability_->take_latest(s) || stability;
      std::this_thread::sleep_for(milliseconds(10));
    }
    ASSERT_TRUE(states && stability) << "the secured robot did not come up:\n"
                                     << gateway_->stdout_text() << gateway_->stderr_text() << control_->stdout_text()
                                     << control_->stderr_text();
  }

  // Gait phases the watcher sees for `d` (consecutive duplicates dropped).
  std::vector<std::uint8_t> watch_phases(std::chrono::milliseconds d) {
    std::vector<std::uint8_t> phases;
    StabilityState s;
    const auto end = Clock::now() + d;
    while (Clock::now() < end) {
      while (watch_stability_->take_latest(s))
        if (phases.empty() || phases.back() != s.phase()) phases.push_back(s.phase());
      std::this_thread::sleep_for(milliseconds(5));
    }
    return phases;
  }

  static bool walked(const std::vector<std::uint8_t>& p) {
    for (std::size_t i = 0; i + 2 < p.size(); ++i)
      if (p[i] == 2 && p[i + 1] == 3 && p[i + 2] == 4) return true;
    return false;
  }

  void TearDown() override {
    // Both must still be running: a crash would make the "nothing received" checks meaningless.
    // Every test of this suite starts the robot.
    ASSERT_TRUE(gateway_ && control_);
    EXPECT_TRUE(gateway_->running()) << gateway_->stdout_text() << gateway_->stderr_text();
    EXPECT_TRUE(control_->running()) << control_->stdout_text() << control_->stderr_text();
  }

  std::string good_;
  std::string control_level_ = "warn";
  std::unique_ptr<Child> gateway_, control_;
  std::unique_ptr<Context> watcher_;
  std::unique_ptr<Reader<JointState>> watch_states_;
  std::unique_ptr<Reader<StabilityState>> watch_stability_;
};

TEST_F(SecureRobot, StandsAndWalksWithEveryParticipantSecured) {
  start_robot();
  const auto stand = cmd("stand", good_);
  ASSERT_EQ(stand.rc, 0) << stand.output;
  const auto walk = cmd("walk", good_);
  ASSERT_EQ(walk.rc, 0) << walk.output;
  const auto phases = watch_phases(seconds(3));
  EXPECT_TRUE(walked(phases)) << "phases seen: " << ::testing::PrintToString(phases);
}

// Who commanded: the control's log names the sender's GUID and the subject of its identity
// certificate (the peer's IdentityToken, docs/security.md).
TEST_F(SecureRobot, TheControlLogsTheCertificateSubjectOfWhoCommanded) {
  control_level_ = "info";
  start_robot();
  const auto stand = cmd("stand", good_);
  ASSERT_EQ(stand.rc, 0) << stand.output;
  std::string log;
  const auto end = Clock::now() + seconds(5);
  while (Clock::now() < end) {
    log = control_->stderr_text() + control_->stdout_text();
    if (log.find("(stand) accepted from ") != std::string::npos) break;
    std::this_thread::sleep_for(milliseconds(20));
  }
  const auto line_at = log.find("(stand) accepted from ");
  ASSERT_NE(line_at, std::string::npos) << log;
  const std::string line = log.substr(line_at, log.find('\n', line_at) - line_at);
  EXPECT_THAT(line, HasSubstr("subject '"));
  EXPECT_THAT(line, HasSubstr("CN=operator"));
}

TEST_F(SecureRobot, WalksInTheSimulationAndPublishesSimTruth) {
  start_robot("sim");
  auto truth = watcher_->create_reader<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.reader);
  const auto stand = cmd("stand", good_);
  ASSERT_EQ(stand.rc, 0) << stand.output;
  const auto walk = cmd("walk", good_);
  ASSERT_EQ(walk.rc, 0) << walk.output;
  const auto phases = watch_phases(seconds(3));
  EXPECT_TRUE(walked(phases)) << "phases seen: " << ::testing::PrintToString(phases);
  hexapod_msgs::msg::SimTruth t;
  ASSERT_TRUE(truth.take_latest(t));  // the gateway's grant covers sim_truth, the monitor's too
  EXPECT_FALSE(t.overturned());
  EXPECT_GT(t.sim_time(), 3.0);
}

TEST_F(SecureRobot, UnauthenticatedFastDdsParticipantReceivesNothingAndItsCommandsHaveNoEffect) {
  start_robot();
  Context outsider(loopback_options());  // same domain, profile and topics, no security
  auto states = outsider.create_reader<JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto stability = outsider.create_reader<StabilityState>(topics::kStability, profiles::kState.reader);
  auto gait = outsider.create_reader<GaitState>(topics::kGaitState, profiles::kState.reader);
  auto commands = outsider.create_writer<GaitCommand>(topics::kGaitCommand, profiles::kGaitCommand.writer);

  GaitCommand c;
  c.controller(1);
  c.step_length(0.04);
  c.step_height(0.03);
  c.period(0.8);
  std::size_t received = 0;
  std::vector<std::uint8_t> phases;
  JointState js;
  StabilityState s;
  GaitState g;
  const auto end = Clock::now() + seconds(4);
  for (std::uint32_t id = 1001; Clock::now() < end; id += 2) {
    c.header().stamp(ros_now());
    c.command(id % 4 == 1 ? 0 : 1);  // STAND, WALK, STAND, ...
    c.command_id(id);
    commands.write(c);
    received += states.take_latest(js) + stability.take_latest(s) + gait.take_latest(g);
    for (const auto& p : watch_phases(milliseconds(100)))
      if (phases.empty() || phases.back() != p) phases.push_back(p);
  }
  EXPECT_EQ(received, 0u);
  EXPECT_FALSE(commands.wait_for_readers(1, milliseconds(10)));
  EXPECT_FALSE(states.wait_for_writers(1, milliseconds(10)));
  // The robot stayed in its start phase (relaxed): no STAND, no WALK took effect.
  EXPECT_EQ(phases, std::vector<std::uint8_t>{0}) << ::testing::PrintToString(phases);
}

TEST_F(SecureRobot, CycloneDdsParticipantReceivesNothing) {
  start_robot();
  const RobotModel model = load_robot_model(HEXAPOD_DEFAULT_ROBOT_FILE);
  std::string names;
  for (const auto& n : model.joint_names()) names += (names.empty() ? "" : ",") + n;
  setenv("CYCLONEDDS_URI", "file://" HEXAPOD_CYCLONE_CONFIG, 1);
  // Subscribes to joint states, IMU, stability and gait state; would send STAND and WALK after
  // one sample of each.
  const auto r = run({HEXAPOD_CYCLONE_CLIENT, "--joint-names", names, "--samples", "1", "--timeout", "4"}, seconds(20));
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(r.rc, 1) << r.output;
  for (const char* t : {"joint_states", "imu", "stability", "gait_state"})
    EXPECT_THAT(r.output, HasSubstr(std::string("/hexapod/") + t + ": 0 samples")) << r.output;
  EXPECT_THAT(r.output, HasSubstr("too few samples before the timeout"));
  EXPECT_EQ(watch_phases(milliseconds(500)), std::vector<std::uint8_t>{0});
}

TEST_F(SecureRobot, MonitorIdentityCannotPublishGaitCommands) {
  start_robot();
  const auto r = cmd("stand", good_, "monitor");
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("identity 'monitor' may not publish rt/hexapod/gait_command"));
  // Nor from a participant of its own: Fast DDS's access control refuses the writer.
  Context monitor(loopback_options(good_, "monitor"));
  EXPECT_THROW(monitor.create_writer<GaitCommand>(topics::kGaitCommand, profiles::kGaitCommand.writer), DdsError);
  EXPECT_EQ(watch_phases(milliseconds(500)), std::vector<std::uint8_t>{0});
  // The same command from the operator identity is accepted.
  const auto ok = cmd("stand", good_, "operator");
  EXPECT_EQ(ok.rc, 0) << ok.output;
}

TEST_F(SecureRobot, CompletePkiOfAnotherCaCannotJoin) {
  start_robot();
  const auto& other = Pki::instance().other();
  // Valid files of their own CA: the checks at start pass, the handshake with the robot fails.
  auto m = common_args("hexapod_monitor", other);
  m.insert(m.end(), {"--json", "--samples", "1", "--duration", "4"});
  const auto monitor = run(m, seconds(20));
  EXPECT_EQ(monitor.rc, 4) << monitor.output;  // 4: no sample before --duration ended
  const auto stand = cmd("stand", other, "", 3.0);
  EXPECT_EQ(stand.rc, 4) << stand.output;
  EXPECT_THAT(stand.output, HasSubstr("no control service"));
  EXPECT_EQ(watch_phases(milliseconds(500)), std::vector<std::uint8_t>{0});
}

// No robot needed: each executable refuses at start, exit 2, with the file and the cause.
class SecureStart : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { setenv("ROS_DOMAIN_ID", std::to_string(random_domain()).c_str(), 1); }
  RunResult start(const std::string& dir, const std::string& identity = "") {
    const std::string exe = GetParam();
    auto a = common_args(GetParam(), dir, identity);
    if (exe == "hexapod_cmd") a.insert(a.begin() + 1, "stand");
    if (exe == "hexapod_gateway") a.insert(a.end(), {"--backend", "loopback"});
    a.insert(a.end(), {"--duration", "5"});
    return run(a, seconds(20));
  }
};

TEST_P(SecureStart, RefusesAMissingFile) {
  const auto d = Pki::instance().copy_of_good(std::string("missing_") + GetParam());
  for (const char* id : {"gateway", "control", "monitor", "operator"})
    std::filesystem::remove(d + "/" + id + "/" + id + ".key");
  const auto r = start(d);
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(".key' does not exist"));
}

TEST_P(SecureStart, RefusesAnExpiredCertificate) {
  const auto r = start(Pki::instance().expired());
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(".pem' expired on Jan  1 00:00:00 2021 GMT"));
}

TEST_P(SecureStart, RefusesACertificateOfAnotherCa) {
  const auto r = start(Pki::instance().mixed(), "gateway");
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gateway.pem' is not signed by the identity CA in"));
}

TEST_P(SecureStart, RefusesAMissingDirectory) {
  const auto r = start("/nonexistent/certs");
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("security directory '/nonexistent/certs' does not exist"));
}

INSTANTIATE_TEST_SUITE_P(EveryService, SecureStart,
                         ::testing::Values("hexapod_gateway", "hexapod_control", "hexapod_monitor", "hexapod_cmd"));

}  // namespace
}  // namespace hexapod::dds::test
