// Permissions that cannot be forged (CVE-2023-24010, unfixed in Debian's Fast DDS
// 2.9.1+deb12u2): the holder of the monitor identity signs, with its own key, permissions that
// grant it the control service's topics (tests/dds/forge-permissions.sh). With one CA for
// identities and permissions a --secure gateway accepted that and executed its joint commands
// (`scripts/measure-security.sh --forgery` shows it); with make-certs.sh's two CAs it must not.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/core/model.hpp"
#include "security_pki.hpp"

namespace hexapod::dds::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;
using diagnostic_msgs::msg::DiagnosticArray;
using hexapod_msgs::msg::JointCommand;
using sensor_msgs::msg::JointState;

std::string bin(const char* name) { return std::string(HEXAPOD_BIN_DIR) + "/" + name; }

std::vector<std::string> service(const char* exe, const std::string& secure, const std::string& identity = "") {
  std::vector<std::string> a{bin(exe), "--profile", "hexapod_participant_loopback", "--log-level", "warn", "--secure", secure};
  if (!identity.empty()) a.insert(a.end(), {"--identity", identity});
  return a;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

class SecureForgedPermissions : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("ROS_DOMAIN_ID", std::to_string(random_domain()).c_str(), 1);
    good_ = Pki::instance().good();
    forged_ = Pki::instance().forged();
    auto g = service("hexapod_gateway", good_);
    g.insert(g.end(), {"--backend", "loopback", "--safe-timeout", "0.5"});
    gateway_ = std::make_unique<Child>(g, temp_path("gateway.err"), temp_path("gateway.out"));
    watcher_ = std::make_unique<Context>(loopback_options(good_, "monitor"));
    diagnostics_ = std::make_unique<Reader<DiagnosticArray>>(
        watcher_->create_reader<DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader));
  }
  void TearDown() override {
    EXPECT_TRUE(gateway_->running()) << gateway_->stdout_text() << gateway_->stderr_text();
  }

  // The gateway's "commands" counter (valid joint commands executed) and "invalid_commands", from
  // the newest /diagnostics it published within `wait`; nullopt when none came.
  std::optional<std::pair<long, long>> gateway_commands(std::chrono::milliseconds wait) {
    std::optional<std::pair<long, long>> seen;
    const auto end = Clock::now() + wait;
    while (Clock::now() < end) {
      diagnostics_->take_each([&](const DiagnosticArray& d) {
        for (const auto& s : d.status()) {
          if (s.name().find("gateway") == std::string::npos) continue;
          long commands = -1, invalid = -1;
          for (const auto& kv : s.values()) {
            if (kv.key() == "commands") commands = std::stol(kv.value());
            if (kv.key() == "invalid_commands") invalid = std::stol(kv.value());
          }
          if (commands >= 0 && invalid >= 0) seen = std::make_pair(commands, invalid);
        }
      });
      if (seen) return seen;
      std::this_thread::sleep_for(milliseconds(20));
    }
    return seen;
  }

  std::string good_, forged_;
  std::unique_ptr<Child> gateway_;
  std::unique_ptr<Context> watcher_;
  std::unique_ptr<Reader<DiagnosticArray>> diagnostics_;
};

TEST_F(SecureForgedPermissions, MonitorSignedPermissionsGetNoJointCommandIntoTheGatewayWhileTheControlIdentityDoes) {
  const auto before = gateway_commands(seconds(20));
  ASSERT_TRUE(before) << "no /diagnostics from the secured gateway:\n" << gateway_->stdout_text() << gateway_->stderr_text();
  ASSERT_EQ(before->first, 0);

  // The attack as first measured: hexapod_control running as the monitor identity with its
  // self-signed permissions (it passes its own start checks, see SecurityFiles.*Forged*) ...
  const std::string forged_summary = temp_path("forged_control.json");
  auto fc = service("hexapod_control", forged_, "monitor");
  fc.insert(fc.end(), {"--controller", "linear-small", "--duration", "6", "--summary", forged_summary});
  Child forged_control(fc, temp_path("forged_control.err"), temp_path("forged_control.out"));

  // ... and a participant of the test with the same files, writing joint commands at 50 Hz
  // whether or not anything matched. Its own access control accepts the forged grant: the writer
  // is created (it would throw without a grant), so what refuses it is the gateway.
  Context forger(loopback_options(forged_, "monitor"));
  auto commands = forger.create_writer<JointCommand>(topics::kJointCommands, profiles::kCommandStream.writer);
  auto states = forger.create_reader<JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  JointCommand c;
  c.position().assign(kJoints, 0.0);
  JointState js;
  std::size_t states_received = 0, written = 0;
  const auto end = Clock::now() + seconds(6);
  for (std::uint64_t seq = 1; Clock::now() < end; ++seq) {
    c.header().stamp(ros_now());
    c.seq(seq);
    written += commands.write(c) ? 1 : 0;
    while (states.take_latest(js)) ++states_received;
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_GT(written, 100u);
  EXPECT_EQ(states_received, 0u);
  EXPECT_FALSE(commands.wait_for_readers(1, milliseconds(10))) << "the gateway matched the forged writer";
  EXPECT_FALSE(states.wait_for_writers(1, milliseconds(10))) << "the gateway matched the forged reader";

  const auto fc_rc = forged_control.wait(seconds(20));
  ASSERT_TRUE(fc_rc.has_value()) << "the forged control did not end";
  EXPECT_EQ(*fc_rc, 0) << forged_control.stderr_text();  // it ran: its own checks accepted the files
  const auto fj = read_json(forged_summary);
  ASSERT_TRUE(fj.is_object()) << forged_control.stderr_text();
  EXPECT_EQ(fj.value("ticks", -1), 0) << "the forged control received joint states and sent commands";

  const auto after = gateway_commands(seconds(3));
  ASSERT_TRUE(after);
  EXPECT_EQ(after->first, 0) << "joint commands of the forged identity were executed";
  EXPECT_EQ(after->second, 0) << "joint commands of the forged identity reached the gateway";

  // The real control identity, same gateway: its commands are executed.
  const std::string control_summary = temp_path("control.json");
  auto rc = service("hexapod_control", good_);
  rc.insert(rc.end(), {"--controller", "linear-small", "--duration", "4", "--summary", control_summary});
  Child control(rc, temp_path("control.err"), temp_path("control.out"));
  const auto control_rc = control.wait(seconds(30));
  ASSERT_TRUE(control_rc.has_value());
  EXPECT_EQ(*control_rc, 0) << control.stderr_text();
  const auto cj = read_json(control_summary);
  ASSERT_TRUE(cj.is_object()) << control.stderr_text();
  EXPECT_GT(cj.value("ticks", 0), 50) << "the control identity got no joint states";
  const auto executed = gateway_commands(seconds(3));
  ASSERT_TRUE(executed);
  EXPECT_GT(executed->first, 50) << "the gateway executed no joint command of the control identity";
  EXPECT_EQ(executed->second, 0);
}

}  // namespace
}  // namespace hexapod::dds::test
