#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "hexapod/service/command_writers.hpp"
#include "hexapod/service/convert.hpp"
#include "hexapod/service/monitor.hpp"
#include "hexapod/core/kinematics.hpp"
#include "robot.hpp"

namespace hexapod::service {
namespace {

CommandWriters::Key key(std::uint8_t n) {
  CommandWriters::Key k{};
  k[0] = n;
  k[15] = 3;
  return k;
}

TEST(CommandWriters, OneCommandingWriterIsNoConflict) {
  CommandWriters w(0.5);
  w.matched(key(1), "A");
  w.commanded(key(1), 0.0);
  EXPECT_FALSE(w.update(0.1));
  EXPECT_FALSE(w.conflicted());
  EXPECT_EQ(w.matched_count(), 1u);
}

TEST(CommandWriters, TwoCommandingWritersConflictAndOneLeavingClearsIt) {
  CommandWriters w(0.5);
  w.matched(key(1), "A (participant 'r1/control pid 1')");
  w.matched(key(2), "B (participant 'intruder')");
  w.commanded(key(1), 0.00);
  w.commanded(key(2), 0.01);
  EXPECT_TRUE(w.update(0.02));
  EXPECT_TRUE(w.conflicted());
  EXPECT_EQ(w.describe(0.02), "2 joint-command writers: A (participant 'r1/control pid 1'), B (participant 'intruder')");
  EXPECT_FALSE(w.update(0.03));  // no change: no second report
  w.unmatched(key(2));
  EXPECT_TRUE(w.update(0.04));
  EXPECT_FALSE(w.conflicted());
}

TEST(CommandWriters, AMatchedButSilentWriterDoesNotHoldAndAWriterFallingSilentClears) {
  CommandWriters w(0.5);
  w.matched(key(1), "A");
  w.matched(key(2), "B");  // e.g. a control killed with SIGKILL: matched until its lease ends
  w.commanded(key(1), 0.0);
  EXPECT_FALSE(w.update(0.1));
  EXPECT_EQ(w.describe(0.1), "2 joint-command writers: A, B (matched, silent)");
  w.commanded(key(2), 0.2);
  w.commanded(key(1), 0.2);
  EXPECT_TRUE(w.update(0.2));
  w.commanded(key(1), 0.6);
  EXPECT_FALSE(w.update(0.6));  // B's last command 0.4 s ago: still within the window
  w.commanded(key(1), 0.8);
  EXPECT_TRUE(w.update(0.8));   // 0.6 s: B is silent, A alone commands
  EXPECT_FALSE(w.conflicted());
}

TEST(CommandWriters, DataBeforeTheMatchCountsAndUnnamedWritersShowTheirGuid) {
  CommandWriters w(0.5);
  w.commanded(key(1), 0.0);
  w.commanded(key(2), 0.0);
  EXPECT_TRUE(w.update(0.0));
  EXPECT_EQ(w.describe(0.0), "2 joint-command writers: 01000000000000000000000000000003, 02000000000000000000000000000003");
}

TEST(CommandWriters, MoreWritersThanTrackedStillConflict) {
  CommandWriters w(0.5);
  for (std::uint8_t i = 0; i < CommandWriters::kCapacity + 2; ++i) w.matched(key(i), "w" + std::to_string(i));
  w.commanded(key(0), 0.0);
  EXPECT_EQ(w.matched_count(), CommandWriters::kCapacity + 2);
  EXPECT_TRUE(w.update(0.0));  // the untracked ones count as commanding
}

hexapod_msgs::msg::GaitCommand walk(double lease) {
  hexapod_msgs::msg::GaitCommand c;
  c.command(1);
  c.step_length(0.04);
  c.step_height(0.03);
  c.period(0.8);
  c.lease_duration(lease);
  return c;
}

TEST(GaitCommandLease, ZeroIsTheDocumentedDefaultNotForever) {
  GaitRequest r;
  EXPECT_EQ(decode_gait_command(walk(0.0), r), "");
  EXPECT_EQ(r.lease, kDefaultWalkLease);
  EXPECT_EQ(kDefaultWalkLease, 2.0);  // docs and GaitCommand.idl say so
  EXPECT_FALSE(r.renew);
  EXPECT_EQ(decode_gait_command(walk(2.0), r), "");
  EXPECT_EQ(r.lease, 2.0);
  EXPECT_EQ(decode_gait_command(walk(kMaxWalkLease), r), "");
}

TEST(GaitCommandLease, RenewIsAWalkRequestMarkedAsRenewalWithItsLease) {
  GaitRequest r;
  auto m = walk(1.5);
  m.command(hexapod_msgs::msg::GaitCommand_Constants::RENEW);
  EXPECT_EQ(decode_gait_command(m, r), "");
  EXPECT_TRUE(r.renew);
  EXPECT_EQ(r.type, GaitCommandType::kWalk);
  EXPECT_EQ(r.lease, 1.5);
  m.command(5);
  EXPECT_NE(decode_gait_command(m, r).find("RENEW 4"), std::string::npos);
}

TEST(GaitCommandLease, NegativeNonFiniteAndTooLongLeasesAreRefused) {
  GaitRequest r;
  for (double bad : {-1.0, kMaxWalkLease + 1.0, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_NE(decode_gait_command(walk(bad), r).find("lease_duration"), std::string::npos) << bad;
}

// A goal beyond a joint's limit is refused whole, naming the joint, not clamped into motion; a goal
// at the limit itself passes. Joint states beyond a limit (a measurement) are not refused.
TEST(JointCommands, AGoalBeyondAJointLimitIsRefusedNotClamped) {
  const RobotModel& m = hexapod::test::robot();
  hexapod_msgs::msg::JointCommand cmd;
  JointVector stand{}, q{};
  standing_pose(m, stand);
  cmd.position().assign(stand.begin(), stand.end());
  EXPECT_EQ(decode_joint_command(cmd, m, q), "");
  cmd.position()[4] = m.joint(4).upper;
  EXPECT_EQ(decode_joint_command(cmd, m, q), "");
  cmd.position()[4] = m.joint(4).upper + 0.01;
  const std::string why = decode_joint_command(cmd, m, q);
  EXPECT_NE(why.find("goal of " + m.joint(4).name), std::string::npos) << why;
  EXPECT_NE(why.find("outside its limits"), std::string::npos) << why;
  cmd.position()[4] = -1e9;
  EXPECT_NE(decode_joint_command(cmd, m, q), "");
  sensor_msgs::msg::JointState js;
  init_joint_state(m, js);
  js.position().assign(stand.begin(), stand.end());
  js.position()[4] = m.joint(4).upper + 0.01;
  EXPECT_EQ(decode_joint_state(js, m, q), "");
}

TEST(DiagnosticNames, TheNodeCarriesTheNamespaceAndItemsFollowRosNodeColonItem) {
  EXPECT_EQ(diagnostic_node("r1", "gateway"), "r1/gateway");
  EXPECT_EQ(diagnostic_node("/fleet/r2", "gateway"), "fleet/r2/gateway");
  std::vector<hw::DiagStatus> in(2);
  in[0].name = "gateway";
  in[0].hardware_id = "loopback";
  in[1].name = "bus";
  in[1].hardware_id = "/dev/ttyUSB0";
  diagnostic_msgs::msg::DiagnosticArray out;
  to_diagnostics(in, diagnostic_node("fleet/r2", "gateway"), {}, out);
  ASSERT_EQ(out.status().size(), 2u);
  EXPECT_EQ(out.status()[0].name(), "fleet/r2/gateway");
  EXPECT_EQ(out.status()[0].hardware_id(), "fleet/r2: loopback");
  EXPECT_EQ(out.status()[1].name(), "fleet/r2/gateway: bus");
  EXPECT_EQ(out.status()[1].hardware_id(), "fleet/r2: /dev/ttyUSB0");
}

diagnostic_msgs::msg::DiagnosticStatus status(const std::string& name, std::uint8_t level, const std::string& message) {
  diagnostic_msgs::msg::DiagnosticStatus s;
  s.name(name);
  s.level(level);
  s.message(message);
  return s;
}

TEST(MonitorDiagnostics, OnlyItsRobotsStatusesAndANewArrayReplacesTheNodesErrors) {
  MonitorState st;
  st.ns = "r1";
  diagnostic_msgs::msg::DiagnosticArray a;
  a.status() = {status("r1/gateway", 2, "hardware fault"), status("r1/gateway: sim", 2, "overturned")};
  diagnostic_msgs::msg::DiagnosticArray other;
  other.status() = {status("r2/gateway", 2, "r2 fault"), status("r1/x/gateway", 2, "nested robot"), status("gateway", 2, "old name")};
  st.update_diagnostics(a);
  st.update_diagnostics(other);  // a newer array of other robots must not hide r1's
  EXPECT_EQ(st.diagnostics_errors, "r1/gateway: hardware fault; r1/gateway: sim: overturned; ");
  diagnostic_msgs::msg::DiagnosticArray ok;
  ok.status() = {status("r1/gateway", 0, "joint commands: active")};
  st.update_diagnostics(ok);
  EXPECT_EQ(st.diagnostics_errors, "");
}

}  // namespace
}  // namespace hexapod::service
