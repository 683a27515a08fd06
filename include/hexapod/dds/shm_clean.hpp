// Removes the shared-memory segments that killed Fast DDS participants leave in /dev/shm.
#pragma once

#include <chrono>
#include <string>

namespace hexapod::dds {

// A Fast DDS segment is a file fastrtps_<16 hex digits> and its lock file <name>_el, which the
// owner keeps flock()ed while it lives (what `fastdds shm clean` checks). Removes the segments
// whose lock is free and whose lock file is older than min_age (a participant starting right now
// creates its lock file just before it locks it: microseconds apart). Not seconds: the lock
// file's age is its owner's lifetime, and a service killed within 2 s of its start kept its
// segment past its own restart (the kill storm's last round, 1 run in 9). Fast DDS itself removes a dead peer's segment
// only from a process that had it open, so one killed with no live peer stays forever without
// this. Ports (fastrtps_port*) are left alone: Fast DDS resets a dead owner's port when it reuses
// it. Returns how many segments it removed.
int remove_stale_shm_segments(const std::string& dir = "/dev/shm",
                              std::chrono::milliseconds min_age = std::chrono::milliseconds(250));

}  // namespace hexapod::dds
