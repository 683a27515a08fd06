// The fuzzy gain schedule of an FLL rule base (config/fuzzy_pd.fll) behind the core's GainSchedule
// interface: fuzzylite parses the file, the allocation-free engine of src/fuzzy evaluates it.
#pragma once

#include <memory>
#include <string>

#include "hexapod/core/posture.hpp"

namespace hexapod::service {

// Throws std::exception when the file cannot be read or is not a usable rule base.
std::unique_ptr<GainSchedule> load_fuzzy_schedule(const std::string& fll_path);

}  // namespace hexapod::service
