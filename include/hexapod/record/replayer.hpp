// Republishes a recording of hexapod_record on DDS: every channel on its recorded topic with the
// robot's writer profile of that topic (channel metadata dds_writer_profile), each message at its
// recorded publish time (the writer's source timestamp) scaled by 1/rate, so the monitor, RViz or
// Foxglove see the run as if live.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hexapod/dds/context.hpp"

namespace hexapod::record {

struct ReplayCount {
  std::string topic;
  std::uint64_t published = 0;
};

class Replayer {
 public:
  // Opens the file and makes a writer per channel. Throws mcap::Error for the file,
  // std::runtime_error for a channel whose type or profile it does not know, dds::DdsError.
  Replayer(const dds::ContextOptions& options, const std::string& path);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // Plays the file once from the start; stops early when `stop` is set. rate > 0 (1: recorded pace).
  // Returns false when the file turned out truncated (what it held was played).
  bool play(double rate, const std::atomic<bool>& stop);
  // Waits until every channel has a reader (up to `timeout`), or only the channels of the topics
  // named in `only` (their ROS names, as counts() gives them): the best-effort topics have no
  // history for a late joiner. False when some channel had none by then.
  bool wait_for_readers(std::chrono::milliseconds timeout, const std::atomic<bool>& stop,
                        const std::vector<std::string>& only = {}) const;
  std::vector<ReplayCount> counts() const;

  struct Channel;  // a typed writer (replayer.cpp)

 private:
  std::string path_;
  std::vector<std::unique_ptr<Channel>> channels_;  // by MCAP channel id order
  std::vector<int> by_id_;                          // channel id -> index into channels_, -1 none
  std::unique_ptr<dds::Context> ctx_;
};

}  // namespace hexapod::record
