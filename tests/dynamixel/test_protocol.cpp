// Codec against the worked examples of the Robotis Dynamixel 1.0 manuals (RX-28 / DX series).
#include <gtest/gtest.h>

#include <vector>

#include "hexapod/protocol/dynamixel.hpp"

namespace dx = hexapod::dynamixel;

namespace {
std::vector<std::uint8_t> bytes(const dx::Packet& p) { return {p.bytes.begin(), p.bytes.begin() + static_cast<long>(p.size)}; }
using V = std::vector<std::uint8_t>;
}  // namespace

TEST(DynamixelProtocol, PingExampleFromManual) {
  dx::Packet p;
  ASSERT_TRUE(dx::build_ping(1, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
}

TEST(DynamixelProtocol, ReadTemperatureExampleFromManual) {
  // Example 2: read 1 byte at 0x2B (present temperature) of ID 1.
  dx::Packet p;
  ASSERT_TRUE(dx::build_read(1, dx::reg::kPresentTemperature, 1, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));
  // Its status packet: temperature 0x20 (32 deg C).
  const std::uint8_t t = 0x20;
  ASSERT_TRUE(dx::build_status(1, 0, &t, 1, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB}));
}

TEST(DynamixelProtocol, WriteIdBroadcastExampleFromManual) {
  // Example: set the ID of every servo to 1: WRITE_DATA to 0xFE at address 3.
  dx::Packet p;
  const std::uint8_t one = 1;
  ASSERT_TRUE(dx::build_write(dx::kBroadcastId, dx::reg::kId, &one, 1, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0xFE, 0x04, 0x03, 0x03, 0x01, 0xF6}));
}

TEST(DynamixelProtocol, WriteMinimumPunchExampleFromManual) {
  // DX manual example 20: ID 0, address 0x30, data 0x40 0x00; status FF FF 00 02 00 FD.
  dx::Packet p;
  const std::uint8_t d[2] = {0x40, 0x00};
  ASSERT_TRUE(dx::build_write(0, dx::reg::kPunch, d, 2, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x00, 0x05, 0x03, 0x30, 0x40, 0x00, 0x87}));
  ASSERT_TRUE(dx::build_status(0, 0, nullptr, 0, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x00, 0x02, 0x00, 0xFD}));
  ASSERT_TRUE(dx::build_status(0, static_cast<std::uint8_t>(dx::ErrorBit::kRange), nullptr, 0, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0x00, 0x02, 0x08, 0xF5}));
}

TEST(DynamixelProtocol, SyncWriteExampleFromManual) {
  // Example 5: four servos, goal position and moving speed (address 0x1E, 4 bytes each).
  const std::uint8_t ids[4] = {0, 1, 2, 3};
  const std::uint8_t data[16] = {0x10, 0x00, 0x50, 0x01, 0x20, 0x02, 0x60, 0x03,
                                 0x30, 0x00, 0x70, 0x01, 0x20, 0x02, 0x80, 0x03};
  dx::Packet p;
  ASSERT_TRUE(dx::build_sync_write(dx::reg::kGoalPosition, 4, ids, data, 4, p));
  EXPECT_EQ(bytes(p), (V{0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01,
                         0x01, 0x20, 0x02, 0x60, 0x03, 0x02, 0x30, 0x00, 0x70, 0x01, 0x03, 0x20,
                         0x02, 0x80, 0x03, 0x12}));
}

TEST(DynamixelProtocol, SyncWriteOfEighteenGoalsIsSixtyTwoBytes) {
  std::uint8_t ids[18];
  std::uint8_t data[36] = {};
  for (int i = 0; i < 18; ++i) ids[i] = static_cast<std::uint8_t>(i + 1);
  dx::Packet p;
  ASSERT_TRUE(dx::build_sync_write(dx::reg::kGoalPosition, 2, ids, data, 18, p));
  EXPECT_EQ(p.size, 4u + 2u + 2u + 18u * 3u + 0u);  // header+len, instr+checksum, addr+len, 18*(id+2)
  EXPECT_EQ(p.bytes[3], 18 * 3 + 4);                  // LEN = (L + 1) * N + 4
}

TEST(DynamixelProtocol, BuildersRefuseBadArguments) {
  dx::Packet p;
  EXPECT_FALSE(dx::build_read(dx::kBroadcastId, 36, 2, p));
  EXPECT_EQ(p.size, 0u);
  EXPECT_FALSE(dx::build_read(1, 36, 0, p));
  EXPECT_FALSE(dx::build_write(1, 30, nullptr, 2, p));
  std::uint8_t ids[100] = {};
  std::uint8_t data[400] = {};
  EXPECT_FALSE(dx::build_sync_write(30, 4, ids, data, 100, p));  // more than 253 params
  const std::uint8_t bad_id = 0xFF;
  EXPECT_FALSE(dx::build_sync_write(30, 1, &bad_id, data, 1, p));
}

TEST(DynamixelProtocol, ErrorBitsByName) {
  EXPECT_EQ(dx::error_names(0), "none");
  EXPECT_EQ(dx::error_names(0x01), "input voltage");
  EXPECT_EQ(dx::error_names(0x24), "overheating|overload");
  EXPECT_EQ(dx::error_names(0x7F),
            "input voltage|angle limit|overheating|range|checksum|overload|instruction");
  EXPECT_EQ(dx::error_names(0x80), "bit7");
  EXPECT_TRUE(dx::has(0x20, dx::ErrorBit::kOverload));
  EXPECT_FALSE(dx::has(0x20, dx::ErrorBit::kOverheating));
}

TEST(DynamixelProtocol, ControlTableAddressesOfTheRxSeries) {
  EXPECT_EQ(dx::reg::kReturnDelayTime, 5);
  EXPECT_EQ(dx::reg::kAlarmShutdown, 18);
  EXPECT_EQ(dx::reg::kTorqueEnable, 24);
  EXPECT_EQ(dx::reg::kGoalPosition, 30);
  EXPECT_EQ(dx::reg::kMovingSpeed, 32);
  EXPECT_EQ(dx::reg::kTorqueLimit, 34);
  EXPECT_EQ(dx::reg::kPresentPosition, 36);
  EXPECT_EQ(dx::reg::kPresentSpeed, 38);
  EXPECT_EQ(dx::reg::kPresentLoad, 40);
  EXPECT_EQ(dx::reg::kPresentVoltage, 42);
  EXPECT_EQ(dx::reg::kPresentTemperature, 43);
}
