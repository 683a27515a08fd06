#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "hexapod/core/model.hpp"

namespace hexapod {
namespace {

const std::string kRobot = std::string(HEXAPOD_CONFIG_DIR) + "/robot.yaml";

std::string robot_text() {
  std::ifstream in(kRobot);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the first occurrence of `from` in the default description.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = robot_text();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string load_error(const std::string& text) {
  try {
    parse_robot_model(text, "edited.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Model, DefaultDescriptionMatchesThePaper) {
  const RobotModel m = load_robot_model(kRobot);
  EXPECT_NEAR(m.total_mass(), 2.8, 1e-9);  // Section 2
  double leg_length = 0.0;
  for (std::size_t j = 1; j < 4; ++j) leg_length += m.legs[0].dh[j].a;
  EXPECT_NEAR(leg_length, 0.21, 1e-9);
  EXPECT_NEAR(m.legs[0].dh[0].a, 0.05, 1e-12);  // hexagon side 5 cm = circumradius
  EXPECT_EQ(m.joint_names().size(), kJoints);
  EXPECT_EQ(m.joint_names().front(), "FL1_coxa");
  EXPECT_EQ(m.joint_names().back(), "FR3_tibia");
  EXPECT_EQ(m.legs[m.leg_index("FR2")].joints[1].servo, ServoType::RX64);
  EXPECT_EQ(m.legs[m.leg_index("FR2")].joints[0].servo, ServoType::RX28);
  EXPECT_EQ(m.joint_index("FR2_femur"), 13);
  EXPECT_EQ(m.joint_index("XX9_knee"), -1);
  for (const char* a : {"FR1", "FL2", "FR3"}) EXPECT_TRUE(m.in_set_a(m.leg_index(a))) << a;
  for (const char* b : {"FL1", "FR2", "FL3"}) EXPECT_FALSE(m.in_set_a(m.leg_index(b))) << b;
}

TEST(Model, MissingFileNamesTheFile) {
  try {
    load_robot_model("/nonexistent/robot.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
  }
}

TEST(Model, MissingFieldIsNamed) {
  const std::string err = load_error(edited("body_mass: 1.0", "body_mss: 1.0"));
  EXPECT_NE(err.find("edited.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("body_mass"), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
}

TEST(Model, InvalidValuesAreRejectedWithTheField) {
  EXPECT_NE(load_error(edited("mass: 0.140", "mass: .nan")).find("joints.femur.mass"), std::string::npos);
  EXPECT_NE(load_error(edited("mass: 0.140", "mass: -0.1")).find("mass: must be positive"), std::string::npos);
  EXPECT_NE(load_error(edited("lower_deg: -90, upper_deg: 75", "lower_deg: 75, upper_deg: -90")).find("lower must be below upper"), std::string::npos);
  EXPECT_NE(load_error(edited("set_a: [FR1, FL2, FR3]", "set_a: [FR1, FL2, FL1]")).find("partition"), std::string::npos);
  EXPECT_NE(load_error(edited("set_a: [FR1, FL2, FR3]", "set_a: [FR1, FL2, XX3]")).find("unknown leg 'XX3'"), std::string::npos);
  EXPECT_NE(load_error(edited("servo: RX-64", "servo: MX-106")).find("unknown servo"), std::string::npos);
  EXPECT_NE(load_error(edited("servo_ids: [4, 5, 6]", "servo_ids: [4, 5, 1]")).find("duplicate servo id"), std::string::npos);
  EXPECT_NE(load_error(edited("servo_ids: [4, 5, 6]", "servo_ids: [4, 5]")).find("expected 3 entries"), std::string::npos);
  EXPECT_NE(load_error(edited("period: 1.6", "period: fast")).find("gait.period: expected a number"), std::string::npos);
  EXPECT_NE(load_error(edited("alpha_deg: 90", "alpha_deg: 0")).find("coxa-femur-tibia"), std::string::npos);
  EXPECT_NE(load_error(edited("upper_deg: 45", "upper_deg: 170")).find("300 deg"), std::string::npos);
  EXPECT_NE(load_error(edited("{leg: FR2, sign: 1}", "{leg: FR1, sign: 1}")).find("not in set B"), std::string::npos);
  EXPECT_NE(load_error(edited("mode: body_shift", "mode: sideways")).find("compensation.mode: unknown mode"), std::string::npos);
  EXPECT_NE(load_error(edited("law: integrating", "law: fuzzy")).find("compensation.law: unknown law"), std::string::npos);
  EXPECT_EQ(parse_robot_model(edited("law: integrating", "law: positional"), "e.yaml").compensation.law, PostureLaw::kPositional);
  EXPECT_NE(load_error(edited("shift_per_rad: 0.065", "shift_per_rad: 0")).find("shift_per_rad: must be positive"), std::string::npos);
  EXPECT_NE(load_error(edited("handover: 0.06", "handover: -0.01")).find("gait.handover: must be in [0, 0.2] s"), std::string::npos);
  EXPECT_NE(load_error(edited("handover: 0.06", "handover: .nan")).find("gait.handover"), std::string::npos);
  EXPECT_NE(load_error(edited("periodic_target: support", "periodic_target: middle")).find("gait.periodic_target: unknown target"),
            std::string::npos);
  EXPECT_EQ(parse_robot_model(edited("periodic_target: support", "periodic_target: stance"), "e.yaml").gait.periodic_target,
            PeriodicTarget::kStance);
  EXPECT_EQ(parse_robot_model(edited("  handover: 0.06", "  # handover"), "e.yaml").gait.handover, 0.0);  // optional
  EXPECT_NE(load_error("legs: [unclosed").find("not valid YAML"), std::string::npos);
  EXPECT_NE(load_error("- just\n- a list\n").find("expected a mapping"), std::string::npos);
}

}  // namespace
}  // namespace hexapod
