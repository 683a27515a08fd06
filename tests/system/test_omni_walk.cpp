// Walking in any direction through the real services: the simulated robot (MuJoCo, lockstep so a
// loaded machine stalls the simulation, not the data) turns through 90 degrees on the spot, walks
// a sideways metre, and follows a curve on flat ground and up 18 degrees, in each gait (tripod,
// ripple, wave), each commanded as a body velocity (GaitCommand MOTION_VELOCITY, hexapod_cmd walk
// --vx --vy --yaw-rate --gait), with the stability margin positive while walking; and cmd_vel
// (geometry_msgs/Twist) walks the robot and stops it 0.5 s after the last Twist. Measured rates
// are recorded as test properties and printed (the README's table).
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "robot_fixture.hpp"

namespace hexapod::system_test {
namespace {

constexpr double kPeriod = 1.6;  // s, the robot description's gait period, which hexapod_cmd sends

// The mean body velocity is commanded over whole gait cycles (the tripod's body stands still in
// step 2; ripple and wave step in and out with the body still): what the walk should have done is
// cycles * period * velocity.
struct Walked {
  double yaw = 0.0;            // rad, unwrapped
  Eigen::Vector3d moved;       // m, in the body frame {0} at the start (X right, Y forward)
  double min_margin = 1e9;     // m, over every stability sample while walking and supported
  std::uint32_t cycles = 0;    // whole gait cycles walked (GaitState.cycle_count)
  bool stood_again = false;
  bool fault = false;
};

class OmniWalk : public RobotFixture {
 protected:
  void start_sim(const std::string& slope_deg) {
    auto args = common_args("hexapod_gateway");
    args.insert(args.end(), {"--backend", "sim", "--slope-deg", slope_deg, "--lockstep", "--wait-subscribers", "1"});
    gateway_ = std::make_unique<Child>(args, dds::test::temp_path("gateway.err"));
    start_control({"--lockstep", "--controller", "fuzzy"});
  }

  static Eigen::Quaterniond orientation(const hexapod_msgs::msg::SimTruth& t) {
    const auto& q = t.body_orientation();
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }

  // Stands, walks with `walk_args` and watches until the gait is back in step 1.
  Walked walk(const std::vector<std::string>& walk_args, std::chrono::seconds limit) {
    auto truth_reader = ctx_->create_reader<hexapod_msgs::msg::SimTruth>(topics::kSimTruth, profiles::kSensorStream.reader);
    auto stability = ctx_->create_reader<hexapod_msgs::msg::StabilityState>(topics::kStability, profiles::kStability.reader);
    auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
    Walked w;
    EXPECT_EQ(stand_when_ready(), 0);
    hexapod_msgs::msg::SimTruth truth;
    // The stand's motion, then the start pose: a fixed 3 s (the truth reader drained meanwhile),
    // as "at rest" has no signal of its own and the start pose is the reference of the walk.
    const auto settle = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < settle) {
      truth_reader.take_latest(truth);
      std::this_thread::sleep_for(milliseconds(5));
    }
    const Eigen::Quaterniond q0 = orientation(truth);
    const Eigen::Vector3d p0(truth.body_position()[0], truth.body_position()[1], truth.body_position()[2]);
    auto args = walk_args;
    args.insert(args.begin(), {"walk", "--background"});  // renews for --for of robot time, then STOP
    std::string err;
    EXPECT_EQ(cmd(args, &err), 0) << err;
    double last_yaw = 0.0;
    bool walking = false;
    std::vector<dds::Sample<hexapod_msgs::msg::StabilityState>> states;
    hexapod_msgs::msg::GaitState g;
    // Until step 1 again, and 0.5 s more: the lockstep loop runs many times faster than real time,
    // so the last stepping samples can still be in flight when GaitState says it stands.
    auto end = Clock::now() + limit;
    for (bool draining = false; Clock::now() < end;) {
      if (w.stood_again && !draining) {
        draining = true;
        end = std::min(end, Clock::now() + milliseconds(500));
      }
      if (truth_reader.take_latest(truth)) {
        const Eigen::Matrix3d R = (q0.conjugate() * orientation(truth)).toRotationMatrix();
        const double yaw = std::atan2(R(1, 0), R(0, 0));
        w.yaw += std::remainder(yaw - last_yaw, 2 * M_PI);
        last_yaw = yaw;
        w.moved = q0.conjugate() * (Eigen::Vector3d(truth.body_position()[0], truth.body_position()[1], truth.body_position()[2]) - p0);
      }
      states.clear();
      stability.take_all(states);
      for (const auto& s : states) {
        const bool stepping = (s.data.phase() >= 2 && s.data.phase() <= 4) || (s.data.phase() >= 6 && s.data.phase() <= 8);
        if (stepping && !w.stood_again) walking = true;
        if (stepping && s.data.supporting_set() != hexapod_msgs::msg::StabilityState_Constants::NO_SUPPORT)
          w.min_margin = std::min(w.min_margin, s.data.stability_margin());
      }
      while (gait.take_latest(g)) {
        w.fault = w.fault || g.fault();
        w.cycles = std::max(w.cycles, g.cycle_count());
        if (walking && g.phase() == 1) w.stood_again = true;
      }
      std::this_thread::sleep_for(milliseconds(1));
    }
    return w;
  }
};

class OmniGait : public OmniWalk, public ::testing::WithParamInterface<const char*> {
 protected:
  const char* gait() const { return GetParam(); }
  // A walk's lease for `seconds` of motion: ripple and wave first step in for a period.
  std::string lease(double seconds) const {
    return std::to_string(seconds + (std::string(gait()) == "tripod" ? 0.0 : kPeriod));
  }
  void turn(const char* slope_deg);
  void sideways(const char* slope_deg, double metres);
  void curve(const char* slope_deg);
};

// On the slope the uphill direction turns with the robot: from ahead to the left. The lease is
// for 126 deg: the tripod's step 2 guard waits on the slope, so fewer cycles fit in it.
void OmniGait::turn(const char* slope_deg) {
  start_sim(slope_deg);
  const double yaw_rate = 0.3;  // rad/s
  const Walked w = walk({"--gait", gait(), "--yaw-rate", "0.3", "--for", lease(1.4 * M_PI / 2 / yaw_rate)}, std::chrono::seconds(60));
  ASSERT_TRUE(w.stood_again) << "never back in step 1";
  EXPECT_FALSE(w.fault);
  EXPECT_GE(w.yaw, M_PI / 2) << "turned " << w.yaw * 180 / M_PI << " deg";
  const double ratio = w.yaw / (w.cycles * kPeriod * yaw_rate);
  EXPECT_NEAR(ratio, 1.0, 0.2) << w.cycles << " cycles";
  EXPECT_LT(std::hypot(w.moved.x(), w.moved.y()), 0.06) << "drifted " << w.moved.transpose();
  EXPECT_GT(w.min_margin, 0.0);
  RecordProperty("yaw_deg", std::to_string(w.yaw * 180 / M_PI));
  RecordProperty("yaw_ratio", std::to_string(ratio));
  RecordProperty("drift_m", std::to_string(std::hypot(w.moved.x(), w.moved.y())));
  RecordProperty("min_margin_mm", std::to_string(w.min_margin * 1000));
  std::printf("%s turn on the spot on %s deg: %.1f deg in %u cycles (%.1f s): %.3f rad/s, %.2f of the 0.3 commanded; drift "
              "%.3f m, min margin %.1f mm\n", gait(), slope_deg, w.yaw * 180 / M_PI, w.cycles, w.cycles * kPeriod, w.yaw / (w.cycles * kPeriod), ratio,
              std::hypot(w.moved.x(), w.moved.y()), w.min_margin * 1000);
}

// base_link's y (left) is -X of frame {0}. On the slope, across it (uphill is ahead).
void OmniGait::sideways(const char* slope_deg, double metres) {
  start_sim(slope_deg);
  const double vy = 0.03;  // m/s
  const Walked w = walk({"--gait", gait(), "--vy", "0.03", "--for", lease(metres / vy)}, std::chrono::seconds(90));
  ASSERT_TRUE(w.stood_again) << "never back in step 1";
  EXPECT_FALSE(w.fault);
  const double left = -w.moved.x(), forward = w.moved.y();
  EXPECT_GE(left, 0.9 * metres) << "moved " << w.moved.transpose();
  EXPECT_LT(std::abs(forward), 0.15 * left) << "moved " << w.moved.transpose();
  EXPECT_LT(std::abs(w.yaw), 0.15) << "turned " << w.yaw;
  EXPECT_GT(w.min_margin, 0.0);
  const double ratio = left / (w.cycles * kPeriod * vy);
  EXPECT_NEAR(ratio, 1.0, 0.2) << w.cycles << " cycles";
  RecordProperty("left_m", std::to_string(left));
  RecordProperty("speed_ratio", std::to_string(ratio));
  std::printf("%s sideways on %s deg: %.3f m left, %.3f m forward, %.1f deg yaw in %u cycles (%.1f s): %.4f m/s, %.2f of "
              "the 0.03 commanded; min margin %.1f mm\n", gait(), slope_deg, left, forward, w.yaw * 180 / M_PI, w.cycles, w.cycles * kPeriod,
              left / (w.cycles * kPeriod), ratio, w.min_margin * 1000);
}

// A curve: forward while turning, on flat ground and up 18 degrees.
void OmniGait::curve(const char* slope_deg) {
  start_sim(slope_deg);
  const Walked w = walk({"--gait", gait(), "--vx", "0.025", "--yaw-rate", "0.1", "--for", lease(12)}, std::chrono::seconds(60));
  ASSERT_TRUE(w.stood_again) << "never back in step 1";
  EXPECT_FALSE(w.fault);
  const double path = std::hypot(w.moved.x(), w.moved.y());
  EXPECT_GT(w.yaw, 0.5 * 0.1 * 12) << "turned " << w.yaw;
  EXPECT_GT(path, 0.5 * 0.025 * 12) << "moved " << w.moved.transpose();
  EXPECT_GT(w.min_margin, 0.0);
  const double t = w.cycles * kPeriod;
  EXPECT_NEAR(w.yaw / (t * 0.1), 1.0, 0.3) << w.cycles << " cycles";
  RecordProperty("yaw_ratio", std::to_string(w.yaw / (t * 0.1)));
  RecordProperty("min_margin_mm", std::to_string(w.min_margin * 1000));
  std::printf("%s curve on %s deg: %.1f deg yaw, %.3f m (chord) in %u cycles (%.1f s): %.3f rad/s (%.2f of 0.1), %.4f m/s "
              "(%.2f of 0.025; the chord of the arc), min margin %.1f mm\n", gait(), slope_deg, w.yaw * 180 / M_PI, path, w.cycles, t,
              w.yaw / t, w.yaw / (t * 0.1), path / t, path / (t * 0.025), w.min_margin * 1000);
}

TEST_P(OmniGait, TurnsThroughNinetyDegreesOnTheSpot) { turn("0"); }
TEST_P(OmniGait, TurnsThroughNinetyDegreesOnTheSpotOnEighteenDegrees) { turn("18"); }
TEST_P(OmniGait, WalksASidewaysMetre) { sideways("0", 1.0); }
TEST_P(OmniGait, WalksSidewaysHalfAMetreAcrossEighteenDegrees) { sideways("18", 0.5); }
TEST_P(OmniGait, FollowsACurveOnFlatGround) { curve("0"); }
TEST_P(OmniGait, FollowsACurveUpEighteenDegrees) { curve("18"); }

INSTANTIATE_TEST_SUITE_P(Gaits, OmniGait, ::testing::Values("tripod", "ripple", "wave"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

// cmd_vel: Twists at 10 Hz walk the robot (real time, loopback); 0.5 s after the last one the gait
// stops at its next safe phase, back in step 1 within a gait cycle.
TEST_F(OmniWalk, CmdVelWalksAndItsSilenceStopsTheRobot) {
  start_gateway();
  start_control();
  auto twist = ctx_->create_writer<geometry_msgs::msg::Twist>(topics::kCmdVel, profiles::kLatchedWriter);
  auto gait = ctx_->create_reader<hexapod_msgs::msg::GaitState>(topics::kGaitState, profiles::kState.reader);
  ASSERT_EQ(stand_when_ready(), 0);
  ASSERT_TRUE(twist.wait_for_readers(1, std::chrono::seconds(10)));
  geometry_msgs::msg::Twist t;
  t.linear().x(0.02);
  t.angular().z(0.1);
  for (int k = 0; k < 20; ++k) {  // 2 s
    twist.write(t);
    std::this_thread::sleep_for(milliseconds(100));  // pacing: Twists at 10 Hz, as a teleop node sends them
  }
  hexapod_msgs::msg::GaitState g;
  bool walked = false;
  while (gait.take_latest(g)) walked = walked || (g.phase() >= 2 && g.phase() <= 4);
  EXPECT_TRUE(walked || wait_walking(std::chrono::seconds(1))) << "cmd_vel did not walk the robot";
  const auto silent = Clock::now();
  bool stood = false;
  while (!stood && Clock::now() - silent < std::chrono::seconds(4)) {  // 0.5 s lease + at most one 1.6 s cycle
    while (gait.take_latest(g)) stood = g.phase() == 1;
    std::this_thread::sleep_for(milliseconds(5));
  }
  EXPECT_TRUE(stood) << "still walking 4 s after the last Twist";
  EXPECT_GT(Clock::now() - silent, milliseconds(450)) << "stopped before the 0.5 s timeout";
}

}  // namespace
}  // namespace hexapod::system_test
