// robot.yaml's servo_control section: the committed file holds the manual's values, and bad
// values are refused with the field named.
#include <gtest/gtest.h>

#include "hexapod/servo/config.hpp"

namespace hexapod::servo {
namespace {

void expect_manual_defaults(const ServoSettings& s) {
  EXPECT_EQ(s.table.cw_compliance_margin, 1);
  EXPECT_EQ(s.table.ccw_compliance_margin, 1);
  EXPECT_EQ(s.table.cw_compliance_slope, 32);
  EXPECT_EQ(s.table.ccw_compliance_slope, 32);
  EXPECT_EQ(s.table.punch, 32);
  EXPECT_EQ(s.table.torque_limit, 1023);
}

TEST(ServoControlConfig, RobotYamlHoldsTheManualsInitialValues) {
  const ServoControl c = load_servo_control(HEXAPOD_DEFAULT_ROBOT_FILE);
  expect_manual_defaults(c.rx28);
  expect_manual_defaults(c.rx64);
  EXPECT_DOUBLE_EQ(c.rx28.backlash_deg, kDefaultBacklashDeg);
  EXPECT_DOUBLE_EQ(c.rx64.backlash_deg, kDefaultBacklashDeg);
}

TEST(ServoControlConfig, MissingSectionOrKeysKeepTheDefaults) {
  expect_manual_defaults(parse_servo_control("name: x\n", "t").rx28);
  const ServoControl c = parse_servo_control("servo_control:\n  RX-64: {punch: 64, backlash_deg: 0.5}\n", "t");
  EXPECT_EQ(c.rx64.table.punch, 64);
  EXPECT_DOUBLE_EQ(c.rx64.backlash_deg, 0.5);
  EXPECT_EQ(c.rx64.table.cw_compliance_slope, 32);
  expect_manual_defaults(c.rx28);
}

TEST(ServoControlConfig, AlarmRegistersDefaultToTheFactoryValueAndAreRead) {
  const ServoControl c = parse_servo_control("servo_control:\n  RX-64: {alarm_shutdown: 4, alarm_led: 127}\n", "t");
  EXPECT_EQ(c.rx64.alarm_shutdown, 4);
  EXPECT_EQ(c.rx64.alarm_led, 127);
  EXPECT_EQ(c.rx28.alarm_shutdown, kFactoryAlarm);
  EXPECT_EQ(c.rx28.alarm_led, kFactoryAlarm);
  EXPECT_THROW(parse_servo_control("servo_control:\n  RX-28: {alarm_shutdown: 128}\n", "t"), ConfigError);
}

TEST(ServoControlConfig, RefusesUnknownKeysAndValuesOutsideTheWriteRanges) {
  const char* bad[] = {
      "servo_control:\n  RX-28: {compliance: 3}\n",
      "servo_control:\n  RX-28: {cw_compliance_slope: 0}\n",
      "servo_control:\n  RX-28: {ccw_compliance_margin: 255}\n",
      "servo_control:\n  RX-28: {punch: 2000}\n",
      "servo_control:\n  RX-28: {torque_limit: -1}\n",
      "servo_control:\n  RX-28: {punch: 3.5}\n",
      "servo_control:\n  RX-28: {backlash_deg: -0.1}\n",
      "servo_control:\n  AX-12: {punch: 32}\n",
  };
  for (const char* text : bad) {
    try {
      parse_servo_control(text, "robot.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("robot.yaml: servo_control."), std::string::npos) << e.what();
    }
  }
}

TEST(ServoControlConfig, ValidateRefusesATableOutsideTheRanges) {
  ServoControl c;
  EXPECT_NO_THROW(validate(c));
  c.rx64.table.ccw_compliance_slope = 0;
  EXPECT_THROW(validate(c), ConfigError);
}

}  // namespace
}  // namespace hexapod::servo
