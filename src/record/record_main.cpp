// hexapod_record: every topic of one robot into an MCAP file (ros2idl schemas, CDR payloads,
// zstd chunks), readable by Foxglove, the MCAP tools and hexapod_replay.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "hexapod/core/paths.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/mcap/writer.hpp"
#include "hexapod/record/mcap_recorder.hpp"
#include "hexapod/service/options.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::service;
  namespace dds = hexapod::dds;
  namespace mcap = hexapod::mcap;
  CLI::App app{"hexapod_record: records every topic of one robot (joint_states, imu, joint_commands, gait_command,\n"
               "stability, gait_state, gateway_status, sim_truth, /diagnostics, and robot_description, /tf, /tf_static and\n"
               "stability_markers of hexapod_state_publisher) into an MCAP file until --duration ends or\n"
               "SIGINT/SIGTERM. Prints the messages and lost samples per topic at the end."};
  CommonOptions common;
  common.identity = "monitor";  // subscribes only
  std::string out_file;
  std::string compression = "zstd";
  std::string idl_dir;
  add_common_options(app, common);
  app.add_option("--out", out_file, "MCAP file to write (replaced if it exists)")->required();
  app.add_option("--compression", compression, "Chunk compression")->check(CLI::IsMember({"zstd", "none"}))->capture_default_str();
  app.add_option("--idl", idl_dir, "The project's idl/ folder, for the schemas (default: the installed one)");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(common);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_record: %s\n", e.what());
    return kExitUsage;
  }
  if (idl_dir.empty()) idl_dir = hexapod::data_path("idl");

  std::atomic<bool> stop{false};
  dds::SignalWatcher signals([&](int) { stop = true; });  // before the participant: its threads inherit the mask
  mcap::Writer writer;
  std::vector<hexapod::record::TopicCount> counts;
  std::string error;
  try {
    mcap::WriterOptions wo;
    wo.compression = compression == "none" ? mcap::Compression::none : mcap::Compression::zstd;
    writer.open(out_file, wo);
    hexapod::record::McapRecorder recorder(context_options(common), writer, idl_dir);
    const auto t0 = std::chrono::steady_clock::now();
    auto next_flush = t0 + std::chrono::seconds(1);
    while (!stop) {
      if (std::chrono::steady_clock::now() >= next_flush) {
        recorder.flush();
        next_flush += std::chrono::seconds(1);
      }
      if (common.duration > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= common.duration)
        break;
      if (!(error = recorder.error()).empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    recorder.stop();
    counts = recorder.counts();
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "hexapod_record: %s\n", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {  // DdsError, QosFileError, a missing schema file
    std::fprintf(stderr, "hexapod_record: %s\n", e.what());
    return kExitConfig;
  }
  try {
    writer.close();
  } catch (const std::exception& e) {
    if (error.empty()) error = e.what();
  }
  nlohmann::json summary = {{"file", out_file}, {"topics", nlohmann::json::array()}};
  std::uint64_t total = 0, lost = 0, rejected = 0;
  for (const auto& c : counts) {
    std::fprintf(stderr, "hexapod_record: %-28s %8llu messages, %llu lost, %llu malformed, %d writers\n", c.topic.c_str(),
                 static_cast<unsigned long long>(c.written), static_cast<unsigned long long>(c.lost),
                 static_cast<unsigned long long>(c.rejected), c.writers);
    summary["topics"].push_back({{"topic", c.topic}, {"type", c.type}, {"written", c.written}, {"lost", c.lost},
                                 {"rejected", c.rejected}, {"writers", c.writers}});
    total += c.written;
    lost += c.lost;
    rejected += c.rejected;
  }
  summary["messages"] = total;
  summary["lost"] = lost;
  summary["rejected"] = rejected;
  write_summary(common, summary.dump(2));
  if (!error.empty()) {
    std::fprintf(stderr, "hexapod_record: %s\n", error.c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "hexapod_record: %llu messages in %s\n", static_cast<unsigned long long>(total), out_file.c_str());
  return kExitOk;
}
