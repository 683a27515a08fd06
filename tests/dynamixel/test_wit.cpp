// JY-901 WIT frames: known frames, scales, garbage, checksum failures, staleness, commands.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hexapod/dynamixel/imu_tracker.hpp"
#include "hexapod/protocol/wit.hpp"

namespace wit = hexapod::wit;

namespace {
constexpr double kPi = 3.14159265358979323846;
std::vector<wit::WitFrame> feed(wit::WitParser& p, const std::vector<std::uint8_t>& b) {
  p.push(b.data(), b.size());
  std::vector<wit::WitFrame> out;
  wit::WitFrame f;
  while (p.next(f)) out.push_back(f);
  return out;
}
}  // namespace

TEST(Wit, HandBuiltAngleFrame) {
  // 55 53, roll = 0x0800 (2048 -> 11.25 deg), pitch = 0xF800 (-11.25 deg), yaw = 0x4000 (90 deg).
  std::vector<std::uint8_t> b{0x55, 0x53, 0x00, 0x08, 0x00, 0xF8, 0x00, 0x40, 0x00, 0x00};
  unsigned sum = 0;
  for (auto x : b) sum += x;
  b.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  EXPECT_EQ(b.back(), (0x55 + 0x53 + 0x08 + 0xF8 + 0x40) & 0xFF);
  wit::WitParser p;
  const auto frames = feed(p, b);
  ASSERT_EQ(frames.size(), 1u);
  wit::ImuTracker imu;
  imu.apply(frames[0], 1.0);
  const auto& s = imu.sample(1.0);
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.gamma, 11.25 * kPi / 180, 1e-12);
  EXPECT_NEAR(s.beta, -11.25 * kPi / 180, 1e-12);
  EXPECT_NEAR(s.phi, 90.0 * kPi / 180, 1e-12);
  // Quaternion derived from the Z-Y-X angles when the device sends none: w^2 + ... = 1.
  double n = 0;
  for (double c : s.orientation) n += c * c;
  EXPECT_NEAR(n, 1.0, 1e-12);
}

TEST(Wit, ScalesOfAccelerationGyroAndQuaternion) {
  wit::WitParser p;
  std::vector<std::uint8_t> b;
  for (const auto& f : {wit::encode(wit::FrameType::kAcceleration, {0, 0, 2048, 2500}),   // 1 g, 25 C
                        wit::encode(wit::FrameType::kAngularVelocity, {16384, -16384, 0, 0}),  // +-1000 deg/s
                        wit::encode(wit::FrameType::kQuaternion, {32767, 0, 0, 0})}) {
    b.insert(b.end(), f.begin(), f.end());
  }
  const auto frames = feed(p, b);
  ASSERT_EQ(frames.size(), 3u);
  wit::ImuTracker imu;
  for (const auto& f : frames) imu.apply(f, 0.0);
  const auto& s = imu.sample(0.0);
  EXPECT_NEAR(s.linear_acceleration[2], wit::kGravity, 1e-9);
  EXPECT_NEAR(imu.temperature(), 25.0, 1e-12);
  EXPECT_NEAR(s.angular_velocity[0], 1000.0 * kPi / 180, 1e-9);
  EXPECT_NEAR(s.angular_velocity[1], -1000.0 * kPi / 180, 1e-9);
  EXPECT_NEAR(s.orientation[0], 1.0, 1e-12);  // normalised
  EXPECT_TRUE(imu.has_quaternion());
}

TEST(Wit, GarbageAndBadChecksumsAreCountedAndSkipped) {
  wit::WitParser p;
  std::vector<std::uint8_t> b{0x00, 0x55, 0x11, 0x42};  // noise, incl. a 55 that is no header
  auto bad = wit::encode(wit::FrameType::kAngle, {1, 2, 3, 0});
  bad[10] ^= 0x01;
  b.insert(b.end(), bad.begin(), bad.end());
  const auto good = wit::encode(wit::FrameType::kAngle, {4, 5, 6, 0});
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed(p, b);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].v[0], 4);
  EXPECT_EQ(p.stats().checksum_errors, 1u);
  EXPECT_GE(p.stats().garbage_bytes, 3u);
}

TEST(Wit, OnePercentOfBytesRandomised) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::uint8_t> stream;
  std::size_t intact = 0;
  for (int k = 0; k < 3000; ++k) {
    auto f = wit::encode(wit::FrameType::kAngle, {static_cast<std::int16_t>(k), 7, -7, 0});
    bool clean = true;
    for (auto& x : f) {
      if (u(rng) < 0.01) {
        const auto r = static_cast<std::uint8_t>(byte(rng));
        clean = clean && r == x;
        x = r;
      }
    }
    intact += clean ? 1 : 0;
    stream.insert(stream.end(), f.begin(), f.end());
  }
  wit::WitParser p;
  std::size_t decoded = 0, plausible = 0;
  wit::WitFrame f;
  for (std::size_t i = 0; i < stream.size(); i += 13) {
    p.push(stream.data() + i, std::min<std::size_t>(13, stream.size() - i));
    while (p.next(f)) {
      ++decoded;
      if (f.type == 0x53 && f.v[1] == 7 && f.v[2] == -7) ++plausible;
    }
  }
  EXPECT_GE(plausible, intact - 5);
  EXPECT_LE(decoded - plausible, 10u);  // a random 11-byte window passes the sum 1 time in 256
  EXPECT_GT(p.stats().checksum_errors, 0u);
}

TEST(Wit, StaleWhenFramesStop) {
  wit::ImuTracker imu(0.2);
  EXPECT_FALSE(imu.sample(0.0).valid);  // nothing yet
  wit::WitFrame f;
  f.type = 0x53;
  imu.apply(f, 10.0);
  EXPECT_TRUE(imu.sample(10.1).valid);
  EXPECT_FALSE(imu.sample(10.3).valid);
  EXPECT_TRUE(imu.stale(10.3));
}

// Issue 13: a JY-901 whose quaternion frames stop while its angle frames go on must not keep a
// frozen orientation marked valid.
TEST(Wit, AStoppedQuaternionStreamIsInvalidEvenWithAngleFramesGoingOn) {
  wit::WitParser p;
  wit::ImuTracker imu(0.2);
  const auto a = wit::encode(wit::FrameType::kAngle, {0, 0, 0, 0});
  const std::vector<std::uint8_t> angle(a.begin(), a.end());
  const auto qf = wit::encode(wit::FrameType::kQuaternion, {32767, 0, 0, 0});
  const std::vector<std::uint8_t> quat(qf.begin(), qf.end());
  double t = 0.0;
  for (; t < 1.0; t += 0.01) {  // both at 100 Hz
    for (const auto& f : feed(p, angle)) imu.apply(f, t);
    for (const auto& f : feed(p, quat)) imu.apply(f, t);
    ASSERT_TRUE(imu.sample(t).valid) << t;
  }
  for (; t < 1.25; t += 0.01)  // angle frames only: within the timeout still valid
    for (const auto& f : feed(p, angle)) imu.apply(f, t);
  EXPECT_FALSE(imu.sample(t).valid) << "quaternion stream stopped 0.25 s ago";
  for (const auto& f : feed(p, quat)) imu.apply(f, t);
  EXPECT_TRUE(imu.sample(t).valid) << "a new quaternion frame makes it valid again";
}

TEST(Wit, ConfigurationCommands) {
  std::uint16_t code = 0;
  ASSERT_TRUE(wit::rate_code(100.0, code));
  EXPECT_EQ(code, 0x09);
  EXPECT_EQ(wit::write_register(wit::cmd::kRrate, code), (wit::Command{0xFF, 0xAA, 0x03, 0x09, 0x00}));
  EXPECT_EQ(wit::unlock(), (wit::Command{0xFF, 0xAA, 0x69, 0x88, 0xB5}));
  EXPECT_EQ(wit::save(), (wit::Command{0xFF, 0xAA, 0x00, 0x00, 0x00}));
  EXPECT_FALSE(wit::rate_code(42.0, code));
  EXPECT_DOUBLE_EQ(wit::rate_from_code(0x06), 10.0);
}
