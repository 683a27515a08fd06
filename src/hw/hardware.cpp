#include "hexapod/hw/hardware.hpp"

namespace hexapod::hw {

const char* to_string(HwResult r) {
  switch (r) {
    case HwResult::kOk: return "ok";
    case HwResult::kTimeout: return "timeout";
    case HwResult::kBusError: return "bus error";
    case HwResult::kFault: return "fault";
    case HwResult::kClosed: return "closed";
  }
  return "unknown";
}

}  // namespace hexapod::hw
