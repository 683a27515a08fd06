// Randomised worlds: the committed ranges load, a seed draws the same world every time and within
// its ranges, the nominal world changes nothing, and the simulator runs what a draw describes
// (masses, COM, IMU bias, rough ground) with the robot standing on it.
#include <cmath>
#include <string>

#include <mujoco/mujoco.h>

#include "hexapod/core/paths.hpp"
#include "hexapod/sim/errors.hpp"
#include "hexapod/sim/world.hpp"
#include "hexapod/sim/world_draw.hpp"
#include "sim_test_util.hpp"

namespace hexapod::sim::test {
namespace {

WorldRanges committed() { return load_world_ranges(data_path("config/world_ranges.yaml")); }

bool inside(double v, const Range& r) { return v >= r.min - 1e-12 && v <= r.max + 1e-12; }

TEST(WorldDraw, TheCommittedRangesLoadAndEveryDrawLiesInsideThem) {
  const WorldRanges r = committed();
  EXPECT_DOUBLE_EQ(r.foot_friction.min, 0.5);
  EXPECT_DOUBLE_EQ(r.ground_roughness_m.max, 0.005);
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const WorldDraw w = draw_world(r, seed);
    EXPECT_TRUE(inside(w.foot_friction, r.foot_friction));
    EXPECT_TRUE(inside(w.control_latency_periods, r.control_latency_periods));
    EXPECT_TRUE(inside(w.slope_offset_deg, r.slope_offset_deg));
    EXPECT_TRUE(inside(w.truth.body_mass_scale, r.body_mass_scale));
    EXPECT_TRUE(inside(w.truth.ground_roughness, r.ground_roughness_m));
    for (double m : w.truth.link_mass_scale) EXPECT_TRUE(inside(m, r.link_mass_scale));
    for (double c : w.truth.body_com_offset) EXPECT_TRUE(inside(c, r.body_com_offset_m));
    for (double b : w.imu_bias_rad) EXPECT_TRUE(inside(b * 180.0 / M_PI, r.imu_bias_deg));
  }
}

TEST(WorldDraw, ASeedIsOneWorldAndOtherSeedsAreOthers) {
  const WorldRanges r = committed();
  EXPECT_EQ(world_csv_row(draw_world(r, 3)), world_csv_row(draw_world(r, 3)));
  EXPECT_NE(world_csv_row(draw_world(r, 3)), world_csv_row(draw_world(r, 4)));
  // The worlds spread over their ranges: 50 seeds span most of the friction range.
  double lo = 10.0, hi = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    lo = std::min(lo, draw_world(r, seed).foot_friction);
    hi = std::max(hi, draw_world(r, seed).foot_friction);
  }
  EXPECT_LT(lo, 0.6);
  EXPECT_GT(hi, 0.9);
}

TEST(WorldDraw, TheNominalWorldChangesNothing) {
  SimOptions o = lockstep(18.0), before = o;
  apply_world(nominal_world(), o);
  EXPECT_EQ(o.foot_friction, before.foot_friction);
  EXPECT_EQ(o.slope_deg, before.slope_deg);
  EXPECT_EQ(o.bus_latency, before.bus_latency);
  EXPECT_TRUE(o.truth.nominal());
  EXPECT_EQ(generate_mjcf(robot(), o.world()), generate_mjcf(robot(), before.world()));
}

TEST(WorldDraw, BadRangesAreRefusedNamingTheKey) {
  const std::string ok = "foot_friction: {min: 0.5, max: 1.0}\n";
  auto message = [](const std::string& yaml) {
    try {
      parse_world_ranges(yaml, "w.yaml");
    } catch (const SimError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("frobnicate: {min: 0, max: 1}\n").find("unknown key 'frobnicate'"), std::string::npos);
  EXPECT_NE(message("foot_friction: {min: 1.0, max: 0.5}\n").find("foot_friction: min must be <= max"), std::string::npos);
  EXPECT_NE(message("ground_roughness_m: {min: 0, max: 0.2}\n").find("ground_roughness_m must lie in"), std::string::npos);
  EXPECT_NE(message(ok).find("missing key"), std::string::npos);
  EXPECT_NE(message("[1, 2]").find("expected a map"), std::string::npos);
}

TEST(WorldDraw, TheSimulatorRunsTheDrawnMassesComAndBias) {
  WorldDraw w = draw_world(committed(), 5);
  w.truth.body_mass_scale = 1.1;
  w.truth.body_com_offset = {0.008, -0.004, 0.0};
  w.imu_bias_rad = {0.01, -0.02, 0.0};
  w.truth.ground_roughness = 0.0;
  SimOptions o = lockstep(0.0);
  o.imu_angle_noise = 0.0;
  apply_world(w, o);
  SimOptions unbiased = o;
  unbiased.imu_bias = {};
  SimBackend sim(robot(), o), twin(robot(), unbiased);
  ASSERT_EQ(sim.start(), hw::HwResult::kOk);
  ASSERT_EQ(twin.start(), hw::HwResult::kOk);
  const mjModel* m = sim.world()->model();
  const int torso = sim.world()->torso_body();
  EXPECT_NEAR(m->body_mass[torso], robot().body_mass * 1.1, 1e-9);
  EXPECT_NEAR(m->body_ipos[3 * torso + 0], 0.008, 1e-9);
  EXPECT_NEAR(m->body_ipos[3 * torso + 1], -0.004, 1e-9);
  hw::RobotState s, t;
  ASSERT_EQ(sim.read(0.0, s), hw::HwResult::kOk);
  ASSERT_EQ(twin.read(0.0, t), hw::HwResult::kOk);
  // The same physics, the IMU off by its bias.
  EXPECT_NEAR(s.imu.gamma - t.imu.gamma, 0.01, 1e-9);
  EXPECT_NEAR(s.imu.beta - t.imu.beta, -0.02, 1e-9);
}

TEST(WorldDraw, TheRobotStandsOnRoughGroundOnAnIncline) {
  WorldDraw w = draw_world(committed(), 9);
  w.truth.ground_roughness = 0.005;
  w.foot_friction = 0.9;
  SimOptions o = lockstep(18.0);
  apply_world(w, o);
  SimBackend sim(robot(), o);
  const hw::HwResult started = sim.start();
  std::vector<hw::DiagStatus> d;
  sim.diagnostics(d);
  ASSERT_EQ(started, hw::HwResult::kOk) << (d.empty() ? "" : d.front().message);
  EXPECT_NE(sim.mjcf().find("type=\"hfield\""), std::string::npos);
  const hw::JointTargets hold = targets(stand());
  hw::RobotState state;
  SimTelemetry t;
  for (int i = 0; i < 150; ++i) {  // 3 s at 50 Hz
    ASSERT_EQ(sim.write(hold), hw::HwResult::kOk);
    ASSERT_EQ(sim.read(0.0, state), hw::HwResult::kOk);
  }
  sim.telemetry(t);
  EXPECT_FALSE(t.overturned);
  EXPECT_LT(t.tilt_deg, 5.0);
  int down = 0;
  for (bool c : t.foot_contact) down += c ? 1 : 0;
  // Stiff legs on bumps of +-5 mm: the body rests on some of its feet, as a table on a rough
  // floor (3 of 6 here), with its centre of mass inside them.
  EXPECT_GE(down, 3);
  EXPECT_GT(t.true_margin_m, 0.0);
  std::printf("rough ground 18 deg: %d feet down, true margin %.1f mm, tilt %.2f deg\n", down, t.true_margin_m * 1e3, t.tilt_deg);
}

}  // namespace
}  // namespace hexapod::sim::test
