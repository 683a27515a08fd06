// hexapod_replay: republishes a hexapod_record MCAP file on DDS at the recorded pace (or --rate),
// once or --loop, with each topic's recorded writer profile.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/mcap/records.hpp"
#include "hexapod/record/replayer.hpp"
#include "hexapod/service/options.hpp"

int main(int argc, char** argv) {
  using namespace hexapod::service;
  namespace dds = hexapod::dds;
  CLI::App app{"hexapod_replay: republishes a recording of hexapod_record on DDS, each topic with its recorded\n"
               "QoS profile, at the recorded pace scaled by --rate; prints the messages published per topic.\n"
               "--namespace is not used: topics keep their recorded names."};
  CommonOptions common;
  common.identity = "replay";
  std::string file;
  double rate = 1.0;
  bool loop = false;
  double wait_s = 2.0;
  add_common_options(app, common);
  app.add_option("file", file, "MCAP file written by hexapod_record")->required()->check(CLI::ExistingFile);
  app.add_option("--rate", rate, "Playback speed, 1 = as recorded")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  app.add_option("--wait-for-readers", wait_s, "Seconds to wait for a subscriber on every topic before playing (0: start at once)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  std::vector<std::string> wait_topics;
  app.add_option("--wait-topics", wait_topics, "Wait for subscribers on these topics only (ROS names, e.g. /hexapod/joint_states), "
                                               "not on every topic")->delimiter(',');
  app.add_flag("--loop", loop, "Play again from the start until SIGINT/SIGTERM or --duration");
  if (const int rc = parse(app, argc, argv); rc >= 0) return rc;
  try {
    finish_common_options(common);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "hexapod_replay: %s\n", e.what());
    return kExitUsage;
  }
  std::atomic<bool> stop{false}, interrupted{false};
  dds::SignalWatcher signals([&](int) { interrupted = stop = true; });
  // --duration ends the replay as a signal would, with exit 0.
  std::thread timer([&] {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(common.duration);
    while (!stop && (common.duration <= 0.0 || std::chrono::steady_clock::now() < end))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  struct Join {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{timer, stop};
  bool truncated = false;
  try {
    hexapod::record::Replayer replayer(context_options(common), file);
    for (const auto& t : wait_topics) {
      const auto counts = replayer.counts();
      if (std::none_of(counts.begin(), counts.end(), [&](const hexapod::record::ReplayCount& c) { return c.topic == t; })) {
        std::string have;
        for (const auto& c : counts) have += (have.empty() ? "" : ", ") + c.topic;
        std::fprintf(stderr, "hexapod_replay: --wait-topics: %s is not in %s (it has %s)\n", t.c_str(), file.c_str(), have.c_str());
        return kExitUsage;
      }
    }
    if (wait_s > 0.0 && !replayer.wait_for_readers(std::chrono::milliseconds(static_cast<long>(wait_s * 1000)), stop, wait_topics))
      std::fprintf(stderr, "hexapod_replay: not every %s has a subscriber after %.1f s, playing anyway\n",
                   wait_topics.empty() ? "topic" : "topic of --wait-topics", wait_s);
    do {
      truncated = !replayer.play(rate, stop) || truncated;
    } while (loop && !stop);
    for (const auto& c : replayer.counts())
      std::fprintf(stderr, "hexapod_replay: %-28s %8llu published\n", c.topic.c_str(), static_cast<unsigned long long>(c.published));
  } catch (const hexapod::mcap::Error& e) {
    std::fprintf(stderr, "hexapod_replay: %s\n", e.what());
    return kExitConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapod_replay: %s\n", e.what());
    return kExitFailure;
  }
  if (truncated) std::fprintf(stderr, "hexapod_replay: %s is truncated (a killed recorder): played what it holds\n", file.c_str());
  return interrupted ? kExitInterrupted : kExitOk;
}
