// Randomised worlds: a seed draws everything a real robot and incline differ by from the model
// (config/world_ranges.yaml names each range and why), the same world for every controller given
// that seed, so comparisons between controllers are paired. The controller keeps the nominal
// description; a draw changes only the simulated physics, sensors and servos (SimOptions).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hexapod/core/model.hpp"
#include "hexapod/sim/mjcf.hpp"
#include "hexapod/sim/sim_backend.hpp"

namespace hexapod::sim {

struct Range {
  double min = 0.0, max = 0.0;
};

struct WorldRanges {
  Range foot_friction{0.9, 0.9};
  Range link_mass_scale{1.0, 1.0};
  Range body_mass_scale{1.0, 1.0};
  Range body_com_offset_m{0.0, 0.0};
  Range imu_bias_deg{0.0, 0.0};
  Range control_latency_periods{1.0, 1.0};
  Range compliance_slope_scale{1.0, 1.0};
  Range punch_scale{1.0, 1.0};
  Range backlash_scale{1.0, 1.0};
  Range ground_roughness_m{0.0, 0.0};
  Range slope_offset_deg{0.0, 0.0};
};

// Throws SimError naming the file and key: unknown or missing key, min > max, a range outside
// what the simulator can run (e.g. friction <= 0, roughness >= 5 cm).
WorldRanges load_world_ranges(const std::string& path);
WorldRanges parse_world_ranges(const std::string& yaml_text, const std::string& source);

// One world. nominal_world() changes nothing.
struct WorldDraw {
  std::uint64_t seed = 0;            // 0: nominal
  double foot_friction = 0.9;
  double control_latency_periods = 1.0;
  double compliance_slope_scale = 1.0, punch_scale = 1.0, backlash_scale = 1.0;
  double slope_offset_deg = 0.0;
  std::array<double, 3> imu_bias_rad{};
  Perturbation truth;
};
WorldDraw nominal_world();
WorldDraw draw_world(const WorldRanges& ranges, std::uint64_t seed);

// Applies a world to the simulator's options: friction, slope, IMU bias, latency (in periods of
// o.control_period), the servos' compliance slope, punch and backlash, masses, COM, ground.
void apply_world(const WorldDraw& w, SimOptions& o);

// Its columns in runs.csv, without a trailing comma: world_seed, friction, ...
std::string world_csv_header();
std::string world_csv_row(const WorldDraw& w);

}  // namespace hexapod::sim
