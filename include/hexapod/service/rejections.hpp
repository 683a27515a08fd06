// What every tool reports of the malformed samples its readers dropped: a JSON object for its
// summary and key-values for its /diagnostics status.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hexapod/dds/listeners.hpp"
#include "hexapod/hw/hardware.hpp"

namespace hexapod::service {

// {"total": N, "by_topic": {"rt/hexapod/cmd_vel": {"total": n, "writers": [{"writer", "participant",
// "count", "by_kind": {"xcdr2": n, ...}, "last"}]}}}
nlohmann::json rejections_json(const std::vector<dds::WriterRejections>& rejections);

// Adds "samples_rejected" and, once there was one, "last_rejected" to a status; raises it to WARN
// while samples were rejected in the last `recent` (the count grew since a report that long ago).
class RejectionReport {
 public:
  explicit RejectionReport(std::chrono::steady_clock::duration recent = std::chrono::seconds(10)) : recent_(recent) {}
  void add_to(hw::DiagStatus& status, const std::vector<dds::WriterRejections>& rejections,
              std::chrono::steady_clock::time_point now);

 private:
  std::chrono::steady_clock::duration recent_;
  std::uint64_t last_total_ = 0;
  std::chrono::steady_clock::time_point last_growth_{};
};

}  // namespace hexapod::service
