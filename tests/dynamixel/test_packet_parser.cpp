// The streaming status parser: exact decoding, and robustness against the faults of a real
// RS-485 bus (noise bytes, truncation, stray IDs, bad checksums).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "hexapod/protocol/packet_parser.hpp"

namespace dx = hexapod::dynamixel;

namespace {

std::vector<std::uint8_t> status(std::uint8_t id, std::uint8_t error, std::vector<std::uint8_t> params) {
  dx::Packet p;
  dx::build_status(id, error, params.data(), params.size(), p);
  return {p.bytes.begin(), p.bytes.begin() + static_cast<long>(p.size)};
}

std::vector<dx::Frame> feed_all(dx::PacketParser& parser, const std::vector<std::uint8_t>& bytes, std::size_t chunk) {
  std::vector<dx::Frame> out;
  dx::Frame f;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    parser.push(bytes.data() + i, std::min(chunk, bytes.size() - i));
    while (parser.next(f)) out.push_back(f);
  }
  return out;
}

}  // namespace

TEST(PacketParser, DecodesTheManualStatusPacket) {
  dx::PacketParser parser;
  const std::vector<std::uint8_t> b{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB};
  const auto frames = feed_all(parser, b, 1);  // byte by byte, as a slow UART delivers them
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 1);
  EXPECT_EQ(frames[0].code, 0);
  ASSERT_EQ(frames[0].n_params, 1);
  EXPECT_EQ(frames[0].params[0], 0x20);
  EXPECT_EQ(parser.stats().frames, 1u);
  EXPECT_EQ(parser.stats().dropped_packets(), 0u);
}

TEST(PacketParser, SkipsGarbageBeforeAHeader) {
  dx::PacketParser parser;
  auto b = std::vector<std::uint8_t>{0x00, 0x13, 0xFF, 0x42, 0xFF};
  const auto good = status(7, 0, {0x00, 0x02});
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed_all(parser, b, 3);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 7);
  EXPECT_EQ(parser.stats().garbage_bytes, 5u);
}

TEST(PacketParser, ExtraLeadingFfIsTolerated) {
  dx::PacketParser parser;
  auto b = status(3, 0, {});
  b.insert(b.begin(), 0xFF);
  const auto frames = feed_all(parser, b, 64);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 3);
}

TEST(PacketParser, BadChecksumIsCountedAndTheNextPacketStillDecodes) {
  dx::PacketParser parser;
  auto bad = status(2, 0, {0x10, 0x02});
  bad.back() ^= 0x5A;
  auto b = bad;
  const auto good = status(2, 0, {0x11, 0x02});
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed_all(parser, b, 2);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].params[0], 0x11);
  EXPECT_EQ(parser.stats().checksum_errors, 1u);
}

TEST(PacketParser, TruncatedPacketDoesNotSwallowTheFollowingOne) {
  // A packet cut after its header and two params, then a complete one: the parser waits, the
  // checksum of the merged candidate fails, and the rescan finds the real packet inside.
  dx::PacketParser parser;
  auto cut = status(5, 0, {0x01, 0x02, 0x03, 0x04});
  cut.resize(7);
  const auto good = status(5, 0, {0xAA, 0x01, 0x00, 0x00});
  auto b = cut;
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed_all(parser, b, 1);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].params[0], 0xAA);
  EXPECT_GE(parser.stats().checksum_errors + parser.stats().length_errors, 1u);
}

TEST(PacketParser, WrongIdAndWrongLengthAreDroppedWhenExpecting) {
  dx::PacketParser parser(52);
  parser.expect(9, 4);
  auto b = status(8, 0, {1, 2, 3, 4});                  // another servo
  const auto short_one = status(9, 0, {1, 2});          // our servo, wrong length
  const auto good = status(9, 0, {0x00, 0x02, 0x00, 0x00});
  b.insert(b.end(), short_one.begin(), short_one.end());
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed_all(parser, b, 5);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 9);
  EXPECT_EQ(parser.stats().wrong_id, 1u);
  EXPECT_EQ(parser.stats().length_errors, 1u);
}

TEST(PacketParser, ImpossibleLengthIsRejectedAtTheHeader) {
  dx::PacketParser parser(52);
  std::vector<std::uint8_t> b{0xFF, 0xFF, 0x01, 0xF0};  // LEN 240 > any RX status
  const auto good = status(1, 0, {});
  b.insert(b.end(), good.begin(), good.end());
  const auto frames = feed_all(parser, b, 64);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(parser.stats().length_errors, 1u);
}

TEST(PacketParser, OnePercentOfBytesRandomised) {
  // 2000 status packets; 1 % of the bytes replaced at random. Every packet that came through
  // untouched must decode with its exact content; none may decode wrong.
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::uint8_t> stream;
  std::vector<bool> intact;
  std::vector<std::vector<std::uint8_t>> sent;
  for (int k = 0; k < 2000; ++k) {
    const auto id = static_cast<std::uint8_t>(1 + k % 18);
    const auto pos = static_cast<std::uint16_t>(k % 1024);
    auto pkt = status(id, 0, {dx::lo_byte(pos), dx::hi_byte(pos), static_cast<std::uint8_t>(k & 0xFF), 0});
    bool clean = true;
    for (auto& b : pkt) {
      if (u(rng) < 0.01) {
        const auto r = static_cast<std::uint8_t>(byte(rng));
        if (r != b) clean = false;
        b = r;
      }
    }
    sent.push_back(pkt);
    intact.push_back(clean);
    stream.insert(stream.end(), pkt.begin(), pkt.end());
  }
  dx::PacketParser parser(52);
  const auto frames = feed_all(parser, stream, 17);
  // Each decoded frame must equal a sent packet that was intact, in order.
  std::size_t next = 0, matched_intact = 0;
  for (const auto& f : frames) {
    bool found = false;
    for (; next < sent.size(); ++next) {
      const auto& s = sent[next];
      if (s[2] == f.id && s[4] == f.code && s[3] == f.n_params + 2 &&
          std::equal(s.begin() + 5, s.end() - 1, f.params.begin())) {
        found = true;
        if (intact[next]) ++matched_intact;
        ++next;
        break;
      }
    }
    ASSERT_TRUE(found) << "decoded a packet that was never sent (id " << int{f.id} << ")";
  }
  const auto n_intact = static_cast<std::size_t>(std::count(intact.begin(), intact.end(), true));
  EXPECT_GT(n_intact, 1800u);              // 10-byte packets at 1 %: about 90 % intact
  EXPECT_GE(matched_intact, n_intact - 5);  // a corrupted neighbour may very rarely take one along
  const auto& st = parser.stats();
  EXPECT_GT(st.checksum_errors + st.length_errors + st.garbage_bytes, 0u);
}

TEST(PacketParser, OverflowKeepsTheNewestBytes) {
  dx::PacketParser parser;
  std::vector<std::uint8_t> junk(3000, 0x00);
  parser.push(junk.data(), junk.size());
  const auto good = status(4, 0, {});
  parser.push(good.data(), good.size());
  dx::Frame f;
  ASSERT_TRUE(parser.next(f));
  EXPECT_EQ(f.id, 4);
  EXPECT_GT(parser.stats().overflow_bytes, 0u);
}
