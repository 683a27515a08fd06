#include "hexapod/sim/world_draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "hexapod/core/units.hpp"
#include "hexapod/sim/errors.hpp"

namespace hexapod::sim {
namespace {

struct Key {
  const char* name;
  Range WorldRanges::*field;
  double lo, hi;  // what the simulator can run
};
const Key kKeys[] = {
    {"foot_friction", &WorldRanges::foot_friction, 0.05, 3.0},
    {"link_mass_scale", &WorldRanges::link_mass_scale, 0.2, 5.0},
    {"body_mass_scale", &WorldRanges::body_mass_scale, 0.2, 5.0},
    {"body_com_offset_m", &WorldRanges::body_com_offset_m, -0.04, 0.04},
    {"imu_bias_deg", &WorldRanges::imu_bias_deg, -10.0, 10.0},
    {"control_latency_periods", &WorldRanges::control_latency_periods, 0.0, 10.0},
    {"compliance_slope_scale", &WorldRanges::compliance_slope_scale, 0.05, 7.0},
    {"punch_scale", &WorldRanges::punch_scale, 0.0, 30.0},
    {"backlash_scale", &WorldRanges::backlash_scale, 0.0, 10.0},
    {"ground_roughness_m", &WorldRanges::ground_roughness_m, 0.0, 0.0499},
    {"slope_offset_deg", &WorldRanges::slope_offset_deg, -10.0, 10.0},
};

double uniform(std::mt19937_64& rng, const Range& r) {
  return r.min == r.max ? r.min : std::uniform_real_distribution<double>(r.min, r.max)(rng);
}

std::uint8_t scaled_u8(std::uint8_t v, double k, int lo, int hi) {
  return static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround(v * k)), lo, hi));
}

void scale(servo::ServoSettings& s, const WorldDraw& w) {
  s.table.cw_compliance_slope = scaled_u8(s.table.cw_compliance_slope, w.compliance_slope_scale, 1, 254);
  s.table.ccw_compliance_slope = scaled_u8(s.table.ccw_compliance_slope, w.compliance_slope_scale, 1, 254);
  s.table.punch = static_cast<std::uint16_t>(std::clamp(static_cast<int>(std::lround(s.table.punch * w.punch_scale)), 0, 1023));
  s.backlash_deg *= w.backlash_scale;
}

}  // namespace

WorldRanges parse_world_ranges(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw SimError(source + ": not YAML: " + e.what());
  }
  if (!root.IsMap()) throw SimError(source + ": expected a map of ranges (foot_friction: {min: .., max: ..}, ...)");
  WorldRanges r;
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    const Key* key = nullptr;
    for (const Key& k : kKeys)
      if (name == k.name) key = &k;
    if (key == nullptr) throw SimError(source + ": unknown key '" + name + "'");
    const YAML::Node& n = kv.second;
    if (!n.IsMap() || !n["min"] || !n["max"]) throw SimError(source + ": " + name + " needs min and max");
    Range v;
    try {
      v.min = n["min"].as<double>();
      v.max = n["max"].as<double>();
    } catch (const YAML::Exception&) {
      throw SimError(source + ": " + name + ": min and max must be numbers");
    }
    if (!std::isfinite(v.min) || !std::isfinite(v.max) || v.min > v.max)
      throw SimError(source + ": " + name + ": min must be <= max, both finite");
    if (v.min < key->lo || v.max > key->hi)
      throw SimError(source + ": " + name + " must lie in [" + std::to_string(key->lo) + ", " + std::to_string(key->hi) + "]");
    r.*(key->field) = v;
  }
  for (const Key& k : kKeys)
    if (!root[k.name]) throw SimError(source + ": missing key '" + std::string(k.name) + "'");
  return r;
}

WorldRanges load_world_ranges(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SimError("cannot read world ranges " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world_ranges(ss.str(), path);
}

WorldDraw nominal_world() { return WorldDraw{}; }

WorldDraw draw_world(const WorldRanges& r, std::uint64_t seed) {
  // Its own stream: the IMU noise and the standing time draw from the seed elsewhere.
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 0x5851F42D4C957F2Dull);
  WorldDraw w;
  w.seed = seed;
  w.foot_friction = uniform(rng, r.foot_friction);
  w.control_latency_periods = uniform(rng, r.control_latency_periods);
  w.compliance_slope_scale = uniform(rng, r.compliance_slope_scale);
  w.punch_scale = uniform(rng, r.punch_scale);
  w.backlash_scale = uniform(rng, r.backlash_scale);
  w.slope_offset_deg = uniform(rng, r.slope_offset_deg);
  for (double& b : w.imu_bias_rad) b = uniform(rng, r.imu_bias_deg) * kDegToRad;
  w.truth.body_mass_scale = uniform(rng, r.body_mass_scale);
  for (double& m : w.truth.link_mass_scale) m = uniform(rng, r.link_mass_scale);
  for (double& c : w.truth.body_com_offset) c = uniform(rng, r.body_com_offset_m);
  w.truth.ground_roughness = uniform(rng, r.ground_roughness_m);
  w.truth.ground_seed = seed;
  return w;
}

void apply_world(const WorldDraw& w, SimOptions& o) {
  if (w.seed == 0) return;  // nominal: the options as they are
  o.foot_friction = w.foot_friction;
  o.slope_deg = std::max(0.0, o.slope_deg + w.slope_offset_deg);
  o.imu_bias = w.imu_bias_rad;
  // A whole number of physics steps, at least one.
  const double steps = std::max(1.0, std::round(w.control_latency_periods * o.control_period / o.physics_step));
  o.bus_latency = steps * o.physics_step;
  scale(o.servo_control.rx28, w);
  scale(o.servo_control.rx64, w);
  o.truth = w.truth;
}

std::string world_csv_header() {
  return "world_seed,world_friction,world_latency_periods,world_compliance_scale,world_punch_scale,"
         "world_backlash_scale,world_slope_offset_deg,world_imu_bias_gamma_deg,world_imu_bias_beta_deg,"
         "world_body_mass_scale,world_link_mass_scale_mean,world_com_x_mm,world_com_y_mm,world_com_z_mm,"
         "world_roughness_mm";
}

std::string world_csv_row(const WorldDraw& w) {
  double mean = 0.0;
  for (double m : w.truth.link_mass_scale) mean += m / static_cast<double>(w.truth.link_mass_scale.size());
  char b[512];
  std::snprintf(b, sizeof b, "%llu,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%.2f,%.2f,%.2f,%.2f",
                static_cast<unsigned long long>(w.seed), w.foot_friction, w.control_latency_periods,
                w.compliance_slope_scale, w.punch_scale, w.backlash_scale, w.slope_offset_deg,
                w.imu_bias_rad[0] / kDegToRad, w.imu_bias_rad[1] / kDegToRad, w.truth.body_mass_scale, mean,
                w.truth.body_com_offset[0] * 1e3, w.truth.body_com_offset[1] * 1e3, w.truth.body_com_offset[2] * 1e3,
                w.truth.ground_roughness * 1e3);
  return b;
}

}  // namespace hexapod::sim
