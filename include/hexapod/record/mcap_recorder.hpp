// Records every topic of one robot (and the shared /diagnostics) into an MCAP file as it arrives:
// each sample's CDR payload as the writer sent it (re-serialised by its type support, which for
// these FINAL types gives the same bytes), with its ros2idl schema, the reception time as
// log_time and the writer's source time as publish_time. Callbacks run on Fast DDS's listener
// threads; the MCAP writer is behind one mutex.
//
// No sample lost: the readers keep up to 256 samples per topic between two callbacks, and every
// writer's sequence numbers are checked, so a sample the recorder did not get is counted as lost
// (after the first one it saw from that writer).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hexapod/dds/context.hpp"
#include "hexapod/mcap/writer.hpp"

namespace hexapod::record {

struct TopicCount {
  std::string topic;          // ROS name, "/hexapod/joint_states"
  std::string type;           // "sensor_msgs/msg/JointState"
  std::uint64_t written = 0;  // messages in the file
  std::uint64_t lost = 0;     // gaps in the writers' sequence numbers
  std::uint64_t rejected = 0; // malformed samples dropped (not in the file, not lost)
  int writers = 0;            // distinct writers seen
};

class McapRecorder {
 public:
  // Its own participant from `options`; schemas from idl_dir (the project's idl/). `out` must
  // outlive the recorder. Throws dds::DdsError for an endpoint, std::runtime_error for a schema,
  // mcap::Error for the file.
  McapRecorder(const dds::ContextOptions& options, mcap::Writer& out, const std::string& idl_dir);
  ~McapRecorder();
  McapRecorder(const McapRecorder&) = delete;
  McapRecorder& operator=(const McapRecorder&) = delete;

  // Closes the open chunk, so that what was recorded so far survives a SIGKILL (hexapod_record
  // calls it every second: the writer's own interval is only checked on a write).
  void flush();
  // Stops writing: what arrives afterwards is not recorded, so counts() is then final.
  void stop();
  std::vector<TopicCount> counts() const;
  // The first error of a write (disk full ...), "" while there is none; recording stops on one.
  std::string error() const;

  struct Topic;  // one typed reader and its MCAP channel (mcap_recorder.cpp)

 private:
  mcap::Writer& out_;
  mutable std::mutex mutex_;
  std::string error_;
  bool stopped_ = false;
  std::vector<std::unique_ptr<Topic>> topics_;
  std::unique_ptr<dds::Context> ctx_;  // declared last: its listeners go before the topics they call
};

}  // namespace hexapod::record
