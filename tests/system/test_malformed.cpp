// Malformed samples from an independent participant (hexapod_raw_writer: a TopicDataType of its
// own, none of the project's types) on every topic of a standing robot: non-CDR and XCDR2
// encapsulations, truncation, huge lengths, bool bytes other than 0/1, an older and a longer
// GaitCommand (both WALKs), a longer Twist. Every process that reads them must stay up, keep its
// rate, not move the robot, and count what it dropped in its summary (and the services on
// /diagnostics).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "robot_fixture.hpp"

namespace hexapod::system_test {
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().empty() ? nlohmann::json() : nlohmann::json::parse(ss.str(), nullptr, false);
}

// The last complete JSON line of a monitor's stdout.
nlohmann::json last_json_line(const std::string& text) {
  nlohmann::json last;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) last = j;
  }
  return last;
}

std::uint64_t rejected_on(const nlohmann::json& samples_rejected, const std::string& topic) {
  if (!samples_rejected.is_object() || !samples_rejected.contains("by_topic")) return 0;
  const auto& t = samples_rejected["by_topic"];
  return t.contains(topic) ? t[topic]["total"].get<std::uint64_t>() : 0;
}

class Malformed : public RobotFixture {};

TEST_F(Malformed, EveryProcessSurvivesMalformedSamplesOnEveryTopicAndCountsThem) {
  const std::string gw_sum = dds::test::temp_path("gw.json"), ctl_sum = dds::test::temp_path("ctl.json"),
                    rec_sum = dds::test::temp_path("rec.json"), sp_sum = dds::test::temp_path("sp.json"),
                    mcap = dds::test::temp_path("malformed.mcap");
  start_gateway({"--summary", gw_sum});
  start_control({"--summary", ctl_sum});
  const auto stood = send_gait(0 /*STAND*/, 3, 1, 1.6, std::chrono::seconds(15));
  ASSERT_TRUE(stood && stood->first) << "the control service did not accept STAND";

  auto others = [&](const char* exe, std::vector<std::string> extra, const char* stem) {
    auto args = common_args(exe);
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(args, dds::test::temp_path(std::string(stem) + ".err"),
                                   dds::test::temp_path(std::string(stem) + ".out"));
  };
  auto monitor = others("hexapod_monitor", {"--json", "--refresh", "0.5"}, "monitor");
  auto recorder = others("hexapod_record", {"--out", mcap, "--summary", rec_sum}, "record");
  auto publisher = others("hexapod_state_publisher", {"--summary", sp_sum}, "state_publisher");

  auto commands = ctx_->create_reader<hexapod_msgs::msg::JointCommand>(topics::kJointCommands, profiles::kCommandStream.reader);
  auto states = ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader);
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  auto diagnostics = ctx_->create_reader<diagnostic_msgs::msg::DiagnosticArray>(topics::kDiagnostics, profiles::kDiagnostics.reader);

  // Standing (step 1) and the monitor seeing joint states: everyone is up.
  hexapod_msgs::msg::GaitState g;
  bool standing = false;
  for (const auto end = Clock::now() + std::chrono::seconds(15); Clock::now() < end && !standing;) {
    while (gait.take_latest(g)) standing = g.phase() == hexapod_msgs::msg::GaitState_Constants::PHASE_STEP_1;
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(standing);
  bool monitor_sees = false;
  for (const auto end = Clock::now() + std::chrono::seconds(15); Clock::now() < end && !monitor_sees;) {
    const auto j = last_json_line(monitor->stdout_text());
    monitor_sees = j.is_object() && j["topics"]["joint_states"]["count"].get<std::uint64_t>() > 0;
    std::this_thread::sleep_for(milliseconds(50));
  }
  ASSERT_TRUE(monitor_sees) << monitor->log_tail();

  // The joint commands' rate and the joint positions, before and during the attack.
  sensor_msgs::msg::JointState js;
  std::vector<double> before;
  auto count_for = [&](std::chrono::milliseconds d, Child* until_exit, double* max_dev) {
    std::size_t n = 0;
    const auto t0 = Clock::now();
    while (Clock::now() - t0 < d && (until_exit == nullptr || until_exit->running())) {
      hexapod_msgs::msg::JointCommand c;
      while (commands.take_latest(c)) ++n;
      while (states.take_latest(js)) {
        if (before.empty()) before = js.position();
        if (max_dev != nullptr && js.position().size() == before.size())
          for (std::size_t i = 0; i < before.size(); ++i) *max_dev = std::max(*max_dev, std::abs(js.position()[i] - before[i]));
        while (gait.take_latest(g)) EXPECT_EQ(g.phase(), hexapod_msgs::msg::GaitState_Constants::PHASE_STEP_1);
      }
      std::this_thread::sleep_for(milliseconds(2));
    }
    return static_cast<double>(n) / std::chrono::duration<double>(Clock::now() - t0).count();
  };
  const double rate_before = count_for(std::chrono::milliseconds(2000), nullptr, nullptr);
  ASSERT_GT(rate_before, 40.0);  // 50 Hz

  Child raw({HEXAPOD_RAW_WRITER, "--qos", HEXAPOD_DEFAULT_QOS_FILE, "--profile", profile_, "--seconds", "4",
             "--rate", "100", "--wait", "10"},
            dds::test::temp_path("raw.err"), dds::test::temp_path("raw.out"));
  double max_dev = 0.0;
  const double rate_during = count_for(std::chrono::milliseconds(20000), &raw, &max_dev);
  ASSERT_EQ(raw.wait(std::chrono::seconds(5)).value_or(-1), 0) << raw.stderr_text();
  const auto sent = nlohmann::json::parse(raw.stdout_text(), nullptr, false);
  ASSERT_TRUE(sent.is_object()) << raw.stdout_text();
  for (const auto& [topic, n] : sent["sent"].items()) EXPECT_GT(n.get<int>(), 300) << topic;

  // The services' status on /diagnostics names the drops.
  bool gw_diag = false, ctl_diag = false;
  diagnostic_msgs::msg::DiagnosticArray d;
  for (const auto end = Clock::now() + std::chrono::seconds(5); Clock::now() < end && !(gw_diag && ctl_diag);) {
    while (diagnostics.take_latest(d))
      for (const auto& st : d.status())
        for (const auto& kv : st.values())
          if (kv.key() == "samples_rejected" && kv.value() != "0") {
            gw_diag = gw_diag || st.name() == "hexapod/gateway";
            ctl_diag = ctl_diag || st.name() == "hexapod/control";
          }
    std::this_thread::sleep_for(milliseconds(20));
  }
  EXPECT_TRUE(gw_diag);
  EXPECT_TRUE(ctl_diag);

  for (Child* c : {gateway_.get(), control_.get(), monitor.get(), recorder.get(), publisher.get()})
    ASSERT_TRUE(c->running()) << c->name() << " died:\n" << c->log_tail(20);
  EXPECT_GT(rate_during, 0.9 * rate_before) << "joint commands at " << rate_during << " Hz during, " << rate_before << " before";
  EXPECT_LT(max_dev, 1e-6) << "a joint moved by " << max_dev << " rad";

  for (Child* c : {monitor.get(), recorder.get(), publisher.get(), control_.get(), gateway_.get()})
    EXPECT_EQ(c->terminate(std::chrono::seconds(5)), 0) << c->name() << c->log_tail(20);

  const auto gw = read_json(gw_sum), ctl = read_json(ctl_sum), sp = read_json(sp_sum), rec = read_json(rec_sum);
  const auto mon = last_json_line(monitor->stdout_text());
  EXPECT_EQ(gw["commands_lost"], 0);
  EXPECT_GT(rejected_on(gw["samples_rejected"], "rt/hexapod/joint_commands"), 0u) << gw.dump();
  for (const char* t : {"rt/hexapod/joint_states", "rt/hexapod/imu", "rt/hexapod/gait_command", "rt/hexapod/cmd_vel",
                        "rt/hexapod/gateway_status"})
    EXPECT_GT(rejected_on(ctl["samples_rejected"], t), 0u) << t << " " << ctl["samples_rejected"].dump();
  // The older and the longer GaitCommand, both WALKs, were refused as samples: no verdict, no walk.
  EXPECT_EQ(ctl["gait_commands"]["received"], 1) << ctl.dump();
  for (const char* t : {"rt/hexapod/joint_states", "rt/hexapod/imu", "rt/hexapod/stability"})
    EXPECT_GT(rejected_on(sp["samples_rejected"], t), 0u) << t << " " << sp.dump();
  for (const char* t : {"rt/hexapod/joint_states", "rt/hexapod/imu", "rt/hexapod/joint_commands", "rt/hexapod/stability",
                        "rt/hexapod/gait_state", "rt/diagnostics"})
    EXPECT_GT(rejected_on(mon["samples_rejected"], t), 0u) << t << " " << mon["samples_rejected"].dump();
  ASSERT_TRUE(rec.is_object()) << recorder->log_tail(20);
  for (const auto& t : rec["topics"]) {
    EXPECT_GT(t["rejected"].get<std::uint64_t>(), 0u) << t.dump();
    // Reliable all the way (keep-all reader): a dropped sample is counted as rejected, not as a gap.
    if (t["topic"] == "/hexapod/gait_command") {
      EXPECT_EQ(t["lost"], 0) << t.dump();
    }
  }
  EXPECT_GT(rec["messages"].get<std::uint64_t>(), 0u);
}

}  // namespace
}  // namespace hexapod::system_test
