// Real hardware without --secure: anyone on the DDS domain can publish joint
// commands. hexapod_gateway --backend dynamixel says so at start (a WARN line) and in its
// /diagnostics status; secured, it says nothing of the kind.
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "system_fixture.hpp"

namespace hexapod::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
namespace topics = dds::topics;
namespace profiles = dds::profiles;

class UnsecuredRobot : public SystemFixture {
 protected:
  // Messages of the gateway's own /diagnostics status seen within `wait` (at least one).
  std::vector<std::string> gateway_messages(dds::Reader<diagnostic_msgs::msg::DiagnosticArray>& r, milliseconds wait) {
    std::vector<std::string> seen;
    const auto end = Clock::now() + wait;
    while (seen.size() < 2 && Clock::now() < end) {
      r.take_each([&](const diagnostic_msgs::msg::DiagnosticArray& d) {
        for (const auto& st : d.status())
          if (st.name() == "hexapod/gateway") seen.push_back(st.message());  // its own status, not its items
      });
      std::this_thread::sleep_for(milliseconds(20));
    }
    return seen;
  }
  std::string anyone() const { return std::string("anyone on DDS domain ") + std::getenv("ROS_DOMAIN_ID"); }
};

TEST_F(UnsecuredRobot, TheGatewaySaysAtStartAndOnDiagnosticsThatAnyoneOnTheDomainCanMoveIt) {
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway();
  const auto messages = gateway_messages(diagnostics, milliseconds(15000));
  ASSERT_GE(messages.size(), 2u) << gateway_output();
  for (const auto& m : messages) EXPECT_NE(m.find(anyone() + " can move this robot"), std::string::npos) << m;
  const std::string out = gateway_output();
  EXPECT_NE(out.find("[warning] hexapod_gateway: real hardware without --secure (--insecure): " + anyone()), std::string::npos) << out;
}

// Closed by default: without --secure, and without --insecure to say so on purpose, the gateway of
// the real robot refuses to start, naming both ways out; it never opened the bus.
TEST_F(UnsecuredRobot, WithoutSecureOrInsecureTheGatewayRefusesToStart) {
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway({"--no-insecure"});
  const auto rc = gateway_->wait(std::chrono::seconds(10));
  ASSERT_TRUE(rc.has_value()) << "the gateway started without --secure or --insecure\n" << gateway_output();
  EXPECT_EQ(*rc, 64) << gateway_output();
  const std::string out = gateway_output();
  EXPECT_NE(out.find("--backend dynamixel needs --secure DIR"), std::string::npos) << out;
  EXPECT_NE(out.find("or --insecure"), std::string::npos) << out;
  EXPECT_EQ(out.find("gateway: backend"), std::string::npos) << out;  // never up
}

TEST_F(UnsecuredRobot, SecuredTheGatewaySaysNothingOfTheKind) {
  const std::string certs = dds::test::temp_path("certs");
  std::filesystem::remove_all(certs);
  {
    dds::test::Child mk({HEXAPOD_MAKE_CERTS, certs, "--identities", "gateway monitor"}, dds::test::temp_path("mk.err"));
    ASSERT_EQ(mk.wait(std::chrono::seconds(60)).value_or(-1), 0) << mk.stderr_text();
  }
  dds::ContextOptions o;
  o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  o.participant_profile = "hexapod_participant_loopback";
  o.deadline_scale = kPeriodMs / 20.0;
  o.security = dds::security_files(certs, "monitor");
  dds::Context watcher(o);
  auto diagnostics = watcher.create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);
  ASSERT_NO_FATAL_FAILURE(start_emulators());
  start_gateway({"--secure", certs});
  const auto messages = gateway_messages(diagnostics, milliseconds(20000));
  ASSERT_GE(messages.size(), 2u) << gateway_output();
  for (const auto& m : messages) EXPECT_EQ(m.find("anyone"), std::string::npos) << m;
  EXPECT_EQ(gateway_output().find("without --secure"), std::string::npos) << gateway_output();
  std::filesystem::remove_all(certs);
}

}  // namespace
}  // namespace hexapod::test
