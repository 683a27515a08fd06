// One gateway per robot, as the control sees it: which writers publish one sensor stream
// (joint_states or imu). DDS-free: the control's shell passes each sample's writer (its GUID's 16
// bytes) and a readable name the first time it sees one; tests/supervisor drives it with times.
//
// Policy: two writers alive at once is a conflict; a writer replaced by another is not. A gateway
// restarted (kill -9, then a new process) has a new writer GUID, and the old writer stays matched
// until its participant's lease runs out (Fast DDS default 20 s), so matches cannot tell the two
// apart; samples can: a conflict begins when a writer that published within kWindow publishes
// again after another writer did (the two interleave, so both are alive). It ends once only one
// writer has published for kWindow.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hexapod::supervisor {

// A writer's 16-byte key (GUID prefix and entity id) in hex, for a writer that has no description yet.
std::string writer_key_hex(const std::array<std::uint8_t, 16>& key);

class SensorWriters {
 public:
  using Key = std::array<std::uint8_t, 16>;
  static constexpr std::size_t kCapacity = 8;  // writers tracked; the oldest-seen slot is reused beyond
  static constexpr double kWindow = 1.0;       // s

  explicit SensorWriters(const char* stream, double window = kWindow) : stream_(stream), window_(window) {}

  // A sample from writer at now (s). True when the writer is new: name() it (allocates only then).
  bool sample(const Key& writer, double now);
  void name(const Key& writer, std::string description);
  // Re-evaluates at now; true when conflicted() changed.
  bool update(double now);
  bool conflicted() const { return conflicted_; }
  // "2 joint_states writers: <name>, <name>": the writers that published within the window.
  std::string describe(double now) const;

 private:
  struct Entry {
    Key key{};
    bool used = false;
    double last = -1.0;
    std::string description;
  };
  Entry* find(const Key& k);
  std::size_t alive(double now) const;

  const char* stream_;
  double window_;
  std::array<Entry, kCapacity> entries_;
  Entry* last_writer_ = nullptr;  // of the newest sample
  bool interleaved_ = false;      // since the last update
  bool conflicted_ = false;
};

}  // namespace hexapod::supervisor
