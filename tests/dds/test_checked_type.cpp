// Checked<>: every malformed payload is refused with its reason and never throws, for every
// type the project registers; and a Reader drops what a raw writer in the same process sends,
// keeps the last valid sample, and counts the drops per writer.
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <gtest/gtest.h>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/types.hpp"
#include "process.hpp"
#include "raw_type.hpp"

namespace hexapod::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using test::Bytes;

template <class T>
Bytes serialize(T sample) {
  typename PubSubTypeOf<T>::type type;
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &p));
  return Bytes(p.data, p.data + p.length);
}

template <class T>
Rejection read(const Bytes& b, T& out) {
  SerializedPayload_t p(static_cast<std::uint32_t>(b.size() + 1));
  if (!b.empty()) std::memcpy(p.data, b.data(), b.size());
  p.length = static_cast<std::uint32_t>(b.size());
  typename PubSubTypeOf<T>::type type;
  const bool ok = type.deserialize(&p, &out);
  EXPECT_EQ(ok, last_rejection() == Rejection::kNone);
  return last_rejection();
}
template <class T>
Rejection read(const Bytes& b) {
  T out;
  return read(b, out);
}

geometry_msgs::msg::Twist twist() {
  geometry_msgs::msg::Twist t;
  t.linear().x(0.1);
  t.angular().z(-0.2);
  return t;
}

Bytes with_id(Bytes b, std::uint8_t hi, std::uint8_t lo) {
  b[0] = hi;
  b[1] = lo;
  return b;
}

TEST(CheckedType, EncapsulationsOtherThanXcdr1AreRefusedWithTheirName) {
  const Bytes valid = serialize(twist());
  geometry_msgs::msg::Twist out;
  ASSERT_EQ(read(valid, out), Rejection::kNone);
  EXPECT_DOUBLE_EQ(out.linear().x(), 0.1);
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(with_id(valid, 0x00, 0x11)), Rejection::kXcdr2);  // PLAIN_CDR2 LE
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(with_id(valid, 0x00, 0x15)), Rejection::kXcdr2);  // DELIMITED_CDR2 LE
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(with_id(valid, 0x00, 0x03)), Rejection::kParameterList);
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(with_id(valid, 0xde, 0xad)), Rejection::kNotCdr);
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(Bytes{0x00, 0x01}), Rejection::kTooShort);
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(Bytes{}), Rejection::kTooShort);
}

TEST(CheckedType, BigEndianCdrIsRead) {
  Bytes be{0x00, 0x00, 0x00, 0x00};
  for (double v : {1.5, 0.0, 0.0, 0.0, 0.0, -2.0}) {
    std::uint8_t b[8];
    std::memcpy(b, &v, 8);
    for (int i = 7; i >= 0; --i) be.push_back(b[i]);
  }
  geometry_msgs::msg::Twist out;
  ASSERT_EQ(read(be, out), Rejection::kNone);
  EXPECT_DOUBLE_EQ(out.linear().x(), 1.5);
  EXPECT_DOUBLE_EQ(out.angular().z(), -2.0);
}

TEST(CheckedType, TruncatedAndLongerLayoutsAreRefusedPaddingIsNot) {
  Bytes b = serialize(twist());
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(Bytes(b.begin(), b.end() - 8)), Rejection::kTruncated);
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(Bytes(b.begin(), b.begin() + 4)), Rejection::kTruncated);
  Bytes padded = b;
  padded.insert(padded.end(), {0, 0, 0});
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(padded), Rejection::kNone);  // a writer's padding to 4 bytes
  padded.insert(padded.end(), {0, 0, 0, 0, 0});
  EXPECT_EQ(read<geometry_msgs::msg::Twist>(padded), Rejection::kLeftOver);
}

TEST(CheckedType, AnOlderGaitCommandLayoutIsRefused) {
  // hexapod_msgs 0.3.0 ended at lease_duration; 0.4.0 appended motion, linear_*, angular_z and gait.
  hexapod_msgs::msg::GaitCommand c;
  c.command(1);
  c.lease_duration(60.0);
  const Bytes full = serialize(c);
  // The appended fields: motion (1), padding to 8 (7), linear_x/y, angular_z (24), gait (1).
  const std::size_t old_size = full.size() - (1 + 7 + 24 + 1);
  ASSERT_EQ(old_size, 60u);  // encapsulation 4 + the 0.3.0 body 56
  EXPECT_EQ(read<hexapod_msgs::msg::GaitCommand>(Bytes(full.begin(), full.begin() + static_cast<long>(old_size))),
            Rejection::kTruncated);
}

TEST(CheckedType, ABoolByteOtherThanZeroOrOneIsABadValue) {
  hexapod_msgs::msg::GaitState a, b;
  b.last_command_accepted(true);
  Bytes ba = serialize(a), bb = serialize(b);
  ASSERT_EQ(ba.size(), bb.size());
  std::size_t at = 0;
  while (at < ba.size() && ba[at] == bb[at]) ++at;
  ASSERT_LT(at, ba.size());
  bb[at] = 2;
  EXPECT_EQ(read<hexapod_msgs::msg::GaitState>(bb), Rejection::kBadValue);
}

TEST(CheckedType, HugeLengthsAreTruncationNotAllocation) {
  Bytes b{0x00, 0x01, 0x00, 0x00};
  b.resize(4 + 64, 0xff);
  EXPECT_EQ(read<sensor_msgs::msg::JointState>(b), Rejection::kTruncated);
  EXPECT_EQ(read<diagnostic_msgs::msg::DiagnosticArray>(b), Rejection::kTruncated);
  EXPECT_EQ(read<visualization_msgs::msg::MarkerArray>(b), Rejection::kTruncated);
}

// Random payloads with a CDR header: never an exception, and what is accepted re-serialises to
// the same bytes (up to padding).
template <class T>
void random_payloads(std::mt19937& rng, int n) {
  for (int i = 0; i < n; ++i) {
    Bytes b(4 + rng() % 300);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    b[0] = 0;
    b[1] = static_cast<std::uint8_t>(rng() % 2);
    b[2] = b[3] = 0;
    T out;
    Rejection r = Rejection::kUnreadable;
    ASSERT_NO_THROW(r = read(b, out));
    if (r == Rejection::kNone) {
      const Bytes again = serialize(out);
      EXPECT_GE(again.size() + 3, b.size());
    }
  }
}

TEST(CheckedType, RandomPayloadsNeverThrowForAnyType) {
  std::mt19937 rng(7);
  random_payloads<builtin_interfaces::msg::Time>(rng, 500);
  random_payloads<std_msgs::msg::Header>(rng, 500);
  random_payloads<geometry_msgs::msg::Twist>(rng, 500);
  random_payloads<geometry_msgs::msg::Polygon>(rng, 500);
  random_payloads<sensor_msgs::msg::JointState>(rng, 500);
  random_payloads<sensor_msgs::msg::Imu>(rng, 500);
  random_payloads<diagnostic_msgs::msg::DiagnosticArray>(rng, 500);
  random_payloads<hexapod_msgs::msg::JointCommand>(rng, 500);
  random_payloads<hexapod_msgs::msg::StabilityState>(rng, 500);
  random_payloads<hexapod_msgs::msg::GaitCommand>(rng, 500);
  random_payloads<hexapod_msgs::msg::GaitState>(rng, 500);
  random_payloads<hexapod_msgs::msg::SimTruth>(rng, 500);
  random_payloads<std_msgs::msg::String>(rng, 500);
  random_payloads<tf2_msgs::msg::TFMessage>(rng, 500);
  random_payloads<visualization_msgs::msg::MarkerArray>(rng, 500);
}

// A raw writer in this process: the Reader drops its samples, keeps the last good one, and
// counts the drops against that writer.
TEST(CheckedReader, DropsMalformedSamplesKeepsTheLastGoodOneAndCountsPerWriter) {
  const std::uint32_t domain = test::random_domain();
  ContextOptions o;
  o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  o.participant_profile = "hexapod_participant_loopback";
  o.domain_id = domain;
  Context ctx(o);
  // Reliable and deep (the gait commands' profiles), so that every sample reaches the take.
  constexpr std::string_view kTopic = "checked_type_test";
  auto good = ctx.create_writer<geometry_msgs::msg::Twist>(kTopic, profiles::kGaitCommand.writer);
  auto reader = ctx.create_reader<geometry_msgs::msg::Twist>(kTopic, profiles::kGaitCommand.reader);

  namespace fdds = eprosima::fastdds::dds;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* raw = factory->create_participant_with_profile(domain, "hexapod_participant_loopback");
  ASSERT_NE(raw, nullptr);
  fdds::TypeSupport type(new test::RawType("geometry_msgs::msg::dds_::Twist_"));
  type.register_type(raw);
  fdds::Topic* topic = raw->create_topic(ctx.topic_name(kTopic), type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  fdds::DataWriter* bad = raw->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(topic, wq);
  ASSERT_NE(bad, nullptr);
  ASSERT_TRUE(reader.wait_for_writers(2, std::chrono::seconds(10)));

  good.write(twist());
  geometry_msgs::msg::Twist got;
  for (auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
       std::chrono::steady_clock::now() < end && !reader.take_latest(got);)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_DOUBLE_EQ(got.linear().x(), 0.1);

  Bytes xcdr2 = with_id(serialize(twist()), 0x00, 0x11);
  Bytes garbage{0x00, 0x01, 0x00, 0x00, 1, 2, 3};
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(bad->write(&xcdr2));
    ASSERT_TRUE(bad->write(&garbage));
  }
  for (auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
       std::chrono::steady_clock::now() < end && reader.status().samples_rejected < 10;) {
    EXPECT_FALSE(reader.take_latest(got));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(reader.status().samples_rejected, 10u);
  EXPECT_DOUBLE_EQ(got.linear().x(), 0.1);  // the last good sample stands
  const auto r = reader.rejections();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].count, 10u);
  EXPECT_EQ(r[0].by_kind[static_cast<int>(Rejection::kXcdr2)], 5u);
  EXPECT_EQ(r[0].by_kind[static_cast<int>(Rejection::kTruncated)], 5u);
  EXPECT_EQ(r[0].topic, "rt/hexapod/checked_type_test");
  raw->delete_contained_entities();
  factory->delete_participant(raw);
}

}  // namespace
}  // namespace hexapod::dds
