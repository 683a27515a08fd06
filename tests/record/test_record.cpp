// hexapod_record and hexapod_replay against the real services: a walk of the loopback robot
// recorded to MCAP loses no sample, reads back completely (our reader and, in CMakeLists.txt, the
// MCAP project's own TypeScript reader), and replays into hexapod_monitor at the recorded rates.
#include <algorithm>
#include <csignal>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "hexapod/mcap/reader.hpp"
#include "robot_fixture.hpp"

namespace hexapod::system_test {
namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

class Record : public RobotFixture {
 protected:
  // Walks the loopback robot for `walk_s` seconds while hexapod_record writes `file`; returns
  // the recorder's summary.
  nlohmann::json record_walk(const std::string& file, double walk_s, std::vector<std::string> extra = {}) {
    start_gateway();
    start_control();
    const std::string summary = dds::test::temp_path("record_summary.json");
    auto args = common_args("hexapod_record");
    args.insert(args.end(), {"--out", file, "--summary", summary});
    *(std::find(args.begin(), args.end(), "--log-level") + 1) = "info";  // its "writer matched" lines
    args.insert(args.end(), extra.begin(), extra.end());
    Child rec(args, dds::test::temp_path("record.err"));
    // The recorder has matched our gait_command writer before the first command (its keep-last-1
    // history would not repair a sample written before that).
    make_gait_writer();
    bool matched = false;
    for (const auto end = Clock::now() + std::chrono::seconds(10); !matched && Clock::now() < end;) {
      matched = rec.stderr_text().find("/hexapod/gait_command: a writer matched") != std::string::npos;
      std::this_thread::sleep_for(milliseconds(20));
    }
    EXPECT_TRUE(matched) << rec.stderr_text();
    EXPECT_EQ(send_gait(0, 3, 11).value_or(std::make_pair(false, std::string("no verdict"))).first, true);
    EXPECT_EQ(send_gait(1, 3, 12).value_or(std::make_pair(false, std::string("no verdict"))).first, true);
    EXPECT_TRUE(wait_walking());
    std::this_thread::sleep_for(std::chrono::duration<double>(walk_s));  // fixed: the recording's length, a parameter
    rec.signal(SIGTERM);
    const auto rc = rec.wait(std::chrono::seconds(5));
    EXPECT_EQ(rc.value_or(-1), 0) << rec.stderr_text();
    recorder_log_ = rec.stderr_text();
    summary_file_ = summary;
    return read_json(summary);
  }
  std::string recorder_log_;
  std::string summary_file_;
};

TEST_F(Record, AWalkRecordedToMcapLosesNoSampleAndReadsBackCompletely) {
  const std::string file = dds::test::temp_path("walk.mcap");
  const nlohmann::json s = record_walk(file, 4.0);
  ASSERT_TRUE(s.is_object()) << recorder_log_;
  std::map<std::string, std::uint64_t> written;
  std::map<std::string, int> writers;
  for (const auto& t : s["topics"]) {
    written[t["topic"]] = t["written"];
    writers[t["topic"]] = t["writers"];
    EXPECT_EQ(t["lost"], 0) << t["topic"] << "\n" << recorder_log_;
  }
  // 50 Hz joint states, imu, commands and stability for at least the 4 s walk.
  for (const char* topic : {"/hexapod/joint_states", "/hexapod/imu", "/hexapod/joint_commands", "/hexapod/stability"})
    EXPECT_GE(written[topic], 180u) << topic << "\n" << recorder_log_;
  EXPECT_GE(written["/hexapod/gait_command"], 2u);
  EXPECT_GE(written["/diagnostics"], 3u);

  // Our reader: every message, on the channel the summary names, with the writer's sequence
  // numbers contiguous on each channel of one writer (/diagnostics has two, the gateway's and
  // the control's, whose numbers interleave; the recorder's `lost` counts per writer).
  mcap::Reader reader(file);
  std::map<std::uint16_t, std::uint64_t> per_channel;
  std::map<std::uint16_t, std::uint32_t> last_seq;
  std::map<std::uint16_t, bool> one_writer;
  for (const auto& [id, ch] : reader.channels()) one_writer[id] = writers[ch.topic] == 1;
  std::uint64_t gaps = 0;
  const mcap::ReadStatus st = reader.read_all([&](const mcap::Message& m) {
    per_channel[m.channel_id] += 1;
    if (!one_writer[m.channel_id]) return;
    const auto it = last_seq.find(m.channel_id);
    if (it != last_seq.end() && m.sequence != it->second + 1) ++gaps;
    last_seq[m.channel_id] = m.sequence;
  });
  EXPECT_FALSE(st.truncated);
  EXPECT_TRUE(reader.complete());
  for (const auto& [id, ch] : reader.channels()) EXPECT_EQ(per_channel[id], written[ch.topic]) << ch.topic;
  EXPECT_EQ(gaps, 0u);

  // The MCAP project's own reader: every message decodes with its schema, the counts are the
  // recorder's (tests/mcap/js/check_recording.mjs; npm ci of the pinned packages on first use).
  Child node({HEXAPOD_NODE, HEXAPOD_MCAP_JS_DIR "/check_recording.mjs", HEXAPOD_NPM_DIR, file, summary_file_},
             dds::test::temp_path("node.err"), dds::test::temp_path("node.out"));
  EXPECT_EQ(node.wait(std::chrono::seconds(240)).value_or(-1), 0) << node.stdout_text() << node.stderr_text();
  EXPECT_NE(node.stdout_text().find("recording OK"), std::string::npos) << node.stdout_text() << node.stderr_text();
  ::unlink(file.c_str());
  ::unlink(summary_file_.c_str());
}

TEST_F(Record, AReplayedRecordingReachesTheMonitorAtTheRecordedRates) {
  const std::string file = dds::test::temp_path("replay.mcap");
  const nlohmann::json s = record_walk(file, 4.0);
  ASSERT_TRUE(s.is_object()) << recorder_log_;
  gateway_.reset();  // nothing live on the domain: the monitor sees the replay only
  control_.reset();
  auto margs = common_args("hexapod_monitor");
  margs.insert(margs.end(), {"--json", "--refresh", "1", "--duration", "10"});
  Child monitor(margs, dds::test::temp_path("monitor.err"), dds::test::temp_path("monitor.out"));
  // The replay plays once the monitor reads joint_states: the topic counted below has no history
  // for a late joiner, and under ctest -j2 discovery took longer than the default 2 s wait.
  auto rargs = common_args("hexapod_replay");
  rargs.insert(rargs.end(), {"--wait-topics", "/hexapod/joint_states", "--wait-for-readers", "15", file});
  Child replay(rargs, dds::test::temp_path("replay.err"));
  EXPECT_EQ(replay.wait(std::chrono::seconds(20)).value_or(-1), 0) << replay.stderr_text();
  ASSERT_EQ(monitor.wait(std::chrono::seconds(15)).value_or(-1), 0) << monitor.stderr_text();
  // The monitor's joint_states rate while the replay ran, from its counts (its own rate is over a
  // 5 s window, longer than the replay): first line with samples to the last one before the end.
  std::vector<std::pair<double, double>> points;  // (elapsed s, count) where the count grew
  std::istringstream lines(monitor.stdout_text());
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("topics")) continue;
    const double count = j["topics"]["joint_states"]["count"].get<double>();
    if (count > (points.empty() ? 0.0 : points.back().second)) points.emplace_back(j["elapsed_s"].get<double>(), count);
  }
  ASSERT_GE(points.size(), 3u) << monitor.stdout_text();
  const auto& a = points.front();
  const auto& b = points[points.size() - 2];  // the last line may fall after the replay ended
  const double rate = (b.second - a.second) / (b.first - a.first);
  EXPECT_NEAR(rate, 50.0, 5.0) << monitor.stdout_text() << replay.stderr_text();
  // Nearly everything recorded on joint_states reached the monitor (its keep-last-1 best-effort
  // reader may drop a sample when two arrive between its wake-ups).
  std::uint64_t recorded = 0;
  for (const auto& t : s["topics"])
    if (t["topic"] == "/hexapod/joint_states") recorded = t["written"];
  EXPECT_GE(points.back().second, 0.95 * static_cast<double>(recorded)) << replay.stderr_text();
  // A topic to wait for that the recording lacks is a usage error naming the ones it has.
  auto bad = common_args("hexapod_replay");
  bad.insert(bad.end(), {"--wait-topics", "/hexapod/no_such_topic", file});
  Child refused(bad, dds::test::temp_path("replay_bad.err"));
  EXPECT_EQ(refused.wait(std::chrono::seconds(20)).value_or(-1), 64);
  EXPECT_NE(refused.stderr_text().find("/hexapod/no_such_topic is not in"), std::string::npos) << refused.stderr_text();
  EXPECT_NE(refused.stderr_text().find("/hexapod/joint_states"), std::string::npos) << refused.stderr_text();
  ::unlink(file.c_str());
}

}  // namespace
}  // namespace hexapod::system_test
