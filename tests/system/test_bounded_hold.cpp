// Holds that end, through the real processes (gateway --backend loopback --at-start relax, torque
// following the gait, and hexapod_control): a frozen control service leaves the gateway holding
// (HOLD, then SAFE); past --hold-limit the gateway sits the robot down, feet where they are, then
// torque off, and says so in GatewayStatus; the control thawing does not lift it; a commanded
// RELAX ends the sit, and STAND stands the robot up again.
#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hexapod/core/kinematics.hpp"
#include "hexapod_msgs/msg/GatewayStatus.h"
#include "hexapod_msgs/msg/SimTruth.h"
#include "robot.hpp"
#include "robot_fixture.hpp"
#include "settle.hpp"
#include "wait.hpp"

namespace hexapod::system_test {
namespace {

using hexapod::test::hold_for;
using hexapod::test::wait_until;
using Status = hexapod_msgs::msg::GatewayStatus;
constexpr double kHoldLimit = 2.0;  // s, the gateway's --hold-limit here

// Chest height above the feet (m) and the largest horizontal foot offset from `ref` (m).
struct Pose {
  double height = 0.0;
  std::array<Vec3, kLegs> feet{};
};
Pose pose_of(const std::vector<double>& q) {
  Pose p;
  const RobotModel& m = hexapod::test::robot();
  for (std::size_t i = 0; i < kLegs; ++i) {
    p.feet[i] = foot_position(m.legs[i], {q[3 * i], q[3 * i + 1], q[3 * i + 2]});
    p.height -= p.feet[i].z() / kLegs;
  }
  return p;
}

class BoundedHold : public RobotFixture {
 protected:
  void SetUp() override {
    RobotFixture::SetUp();
    states_.emplace(ctx_->create_reader<sensor_msgs::msg::JointState>(topics::kJointStates, profiles::kSensorStream.reader));
    status_.emplace(ctx_->create_reader<Status>(topics::kGatewayStatus, profiles::kState.reader));
  }
  // Polls joint states and the gateway's status until pred(status) or the timeout; the lowest
  // chest and the largest foot drift from `ref` are kept on the way.
  bool watch_until(const std::function<bool(const Status&)>& pred, std::chrono::milliseconds timeout) {
    return wait_until(
        [&] {
          sensor_msgs::msg::JointState js;
          while (states_->take_latest(js))
            if (js.position().size() == kJoints) {
              q_ = js.position();
              if (ref_) {
                const Pose p = pose_of(q_);
                lowest_ = std::min(lowest_, p.height);
                for (std::size_t i = 0; i < kLegs; ++i) drift_ = std::max(drift_, (p.feet[i] - ref_->feet[i]).head<2>().norm());
              }
            }
          Status s;
          while (status_->take_latest(s)) last_ = s;
          return pred(last_);
        },
        timeout, milliseconds(5));
  }
  // The joints at rest (the stand-up done): within tol_rad for `quiet`, at most 20 s.
  bool at_rest(double tol_rad, milliseconds quiet) {
    return hexapod::test::wait_until_still(
        [&]() -> std::optional<std::vector<double>> {
          watch_until([](const Status&) { return true; }, milliseconds(0));
          return q_.empty() ? std::nullopt : std::optional<std::vector<double>>(q_);
        },
        tol_rad, quiet, std::chrono::seconds(20));
  }
  std::optional<dds::Reader<sensor_msgs::msg::JointState>> states_;
  std::optional<dds::Reader<Status>> status_;
  Status last_;
  std::vector<double> q_;
  std::optional<Pose> ref_;
  double lowest_ = INFINITY, drift_ = 0.0;
};

TEST_F(BoundedHold, AFrozenControlEndsInAPlannedSitThatOnlyARelaxEnds) {
  start_gateway({"--at-start", "relax", "--hold-limit", std::to_string(kHoldLimit)});
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_TRUE(at_rest(1e-4, milliseconds(300)));
  ref_ = pose_of(q_);

  control_->signal(SIGSTOP);  // a hung control: its joint commands stop, it says nothing
  const auto frozen = Clock::now();
  const auto is_sit = [](const Status& s) { return s.fault() == hexapod_msgs::msg::GatewayStatus_Constants::FAULT_PLANNED_SIT; };
  ASSERT_TRUE(watch_until(is_sit, milliseconds(static_cast<int>(1000 * (kHoldLimit + 4.0))))) << last_.message() << gateway_->stderr_text();
  const double sit_after = std::chrono::duration<double>(Clock::now() - frozen).count();
  // HOLD after 3.5 periods of silence, then the bound: the sit cannot begin sooner.
  EXPECT_GE(sit_after, kHoldLimit) << last_.message();
  EXPECT_EQ(last_.level(), hexapod_msgs::msg::GatewayStatus_Constants::ERROR);
  EXPECT_NE(last_.message().find("planned sit (safe state held past the hold limit)"), std::string::npos) << last_.message();
  const auto seated = [](const Status& s) { return s.message().find("seated, torque off") != std::string::npos; };
  ASSERT_TRUE(watch_until(seated, std::chrono::seconds(10))) << last_.message();
  const double seated_after = std::chrono::duration<double>(Clock::now() - frozen).count();
  const RobotModel& m = hexapod::test::robot();
  EXPECT_NEAR(lowest_, m.safety.sit_height, 0.003) << "chest above the feet when seated";
  EXPECT_LT(drift_, 0.001) << "a foot moved horizontally during the sit";
  std::printf("frozen control: planned sit began %.2f s after the freeze (hold limit %.1f s), seated after %.2f s: "
              "chest %.0f -> %.0f mm above the feet, feet drifted %.2f mm\n",
              sit_after, kHoldLimit, seated_after, 1e3 * ref_->height, 1e3 * lowest_, 1e3 * drift_);
  RecordProperty("sit_after_ms", static_cast<int>(1000 * sit_after));

  // The control thaws and commands its stance again: the robot stays down.
  control_->signal(SIGCONT);
  const auto down = q_;
  hold_for(milliseconds(1500));  // fixed: for this long nothing may move (checked below)
  watch_until([](const Status&) { return true; }, milliseconds(0));
  EXPECT_TRUE(is_sit(last_)) << last_.message();
  double moved = 0.0;
  for (std::size_t k = 0; k < kJoints; ++k) moved = std::max(moved, std::abs(q_[k] - down[k]));
  EXPECT_LT(moved, 1e-6) << "the robot moved after its sit";
  std::string why;
  EXPECT_EQ(cmd({"stand"}, &why), 1) << "a STAND before the acknowledgement: " << why;

  // RELAX ends the sit; STAND then stands the robot up from where it sat.
  ASSERT_EQ(cmd({"relax"}, &why), 0) << why;
  ASSERT_TRUE(watch_until([&](const Status& s) { return !is_sit(s) && s.level() != hexapod_msgs::msg::GatewayStatus_Constants::ERROR; },
                          std::chrono::seconds(5)))
      << last_.message();
  ASSERT_EQ(cmd({"stand"}, &why), 0) << why;
  ASSERT_TRUE(watch_until([&](const Status&) { return !q_.empty() && pose_of(q_).height > ref_->height - 0.002; },
                          std::chrono::seconds(10)));
}

// The same sit on the MuJoCo robot standing on an incline, facing uphill: the ground truth says
// whether the COM stayed inside the feet in contact all the way down (true margin, along gravity)
// and how far the chest travelled horizontally. Measured (20 mm/s, 3 runs): min margin 74-128, 74, 64 mm on
// 0, 18, 26 deg, chest at most 1.1, 4.1, 5.4 mm; a foot now and then unloads for a sample (all six down in
// 188-211 of about 200 samples, never fewer than 4; also at 10 mm/s, and on flat ground).
class SitOnIncline : public BoundedHold, public ::testing::WithParamInterface<double> {};

TEST_P(SitOnIncline, TheComStaysInsideTheFeetAllTheWayDown) {
  const double slope = GetParam();
  auto truth = ctx_->create_reader<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.reader);
  gateway_ = std::make_unique<Child>(
      std::vector<std::string>{bin("hexapod_gateway"), "--profile", profile_, "--log-level", "warn", "--backend", "sim",
                               "--slope-deg", std::to_string(slope), "--at-start", "relax", "--hold-limit",
                               std::to_string(kHoldLimit)},
      dds::test::temp_path("gateway.err"));
  start_control();
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_TRUE(at_rest(0.006, milliseconds(500)));  // one encoder count: the sim reports counts
  hexapod_msgs::msg::SimTruth t;
  auto latest_truth = [&] {
    bool any = false;
    while (truth.take_latest(t)) any = true;
    return any;
  };
  ASSERT_TRUE(wait_until(latest_truth, std::chrono::seconds(2)));
  const double margin_standing = t.true_margin_m(), x0 = t.body_position()[0], y0 = t.body_position()[1];
  ASSERT_FALSE(t.overturned()) << t.overturn_cause();

  control_->signal(SIGSTOP);
  const auto is_sit = [](const Status& s) { return s.fault() == hexapod_msgs::msg::GatewayStatus_Constants::FAULT_PLANNED_SIT; };
  const auto seated = [](const Status& s) { return s.message().find("seated, torque off") != std::string::npos; };
  ASSERT_TRUE(watch_until(is_sit, milliseconds(static_cast<int>(1000 * (kHoldLimit + 4.0))))) << last_.message();
  // Down to the end of the descent (torque still on): the truth on the way.
  double min_margin = INFINITY, max_slide = 0.0;  // slide: the chest's horizontal travel in the world
  int min_feet_down = kLegs, samples = 0, samples_all_down = 0;
  bool overturned = false;
  const bool down = watch_until(
      [&](const Status& s) {
        if (latest_truth()) {
          min_margin = std::min(min_margin, t.true_margin_m());
          max_slide = std::max(max_slide, std::hypot(t.body_position()[0] - x0, t.body_position()[1] - y0));
          int n = 0;
          for (bool c : t.foot_contact()) n += c ? 1 : 0;
          min_feet_down = std::min(min_feet_down, n);
          ++samples;
          samples_all_down += n == static_cast<int>(kLegs) ? 1 : 0;
          overturned = overturned || t.overturned();
        }
        return seated(s);
      },
      std::chrono::seconds(15));
  control_->signal(SIGCONT);
  ASSERT_TRUE(down) << last_.message();
  std::printf("sit on %.0f deg: true margin %.1f mm standing, min %.1f mm on the way down; chest's horizontal travel "
              "%.1f mm; feet down: all six in %d of %d samples, never fewer than %d; overturned before torque off: %s\n",
              slope, 1e3 * margin_standing, 1e3 * min_margin, 1e3 * max_slide, samples_all_down, samples, min_feet_down,
              overturned ? "yes" : "no");
  RecordProperty("min_true_margin_mm", static_cast<int>(1e3 * min_margin));
  EXPECT_FALSE(overturned) << t.overturn_cause();
  EXPECT_GT(min_margin, 0.0);
  EXPECT_GE(min_feet_down, 4);
  EXPECT_LT(max_slide, 0.010);
}

INSTANTIATE_TEST_SUITE_P(Slopes, SitOnIncline, ::testing::Values(0.0, 18.0, 26.0),
                         [](const ::testing::TestParamInfo<double>& i) { return std::to_string(static_cast<int>(i.param)) + "deg"; });

}  // namespace
}  // namespace hexapod::system_test
