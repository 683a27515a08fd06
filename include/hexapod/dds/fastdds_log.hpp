// Fast DDS's own log, through spdlog and rate-limited. Fast DDS logs an error for each sample it
// drops below the API (e.g. a payload larger than a bounded type's history slot): a peer sending
// such samples at 1 kHz would otherwise flood the service's output with 1000 lines a second.
#pragma once

#include <cstdint>

namespace hexapod::dds {

// Replaces Fast DDS's consumers with one that logs each (category, message start) at most once a
// second with the count held back. Idempotent; Context calls it.
void install_fastdds_log();

// Samples Fast DDS dropped in this process because their payload did not fit the reader's history
// ("larger than the history payload size"): too large for the type, so malformed. Not per topic:
// Fast DDS does not say which.
std::uint64_t oversized_samples_dropped();

}  // namespace hexapod::dds
