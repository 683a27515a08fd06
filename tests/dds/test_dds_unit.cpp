// hexapod_dds pieces that need no second process: names, domain ids, ROS time, the rate-limited
// log, QoS file errors, and what the profiles really give once Fast DDS has loaded them.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>

#include "hexapod/dds/context.hpp"
#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/error.hpp"
#include "hexapod/dds/qos_file.hpp"
#include "hexapod/dds/rate_limited_log.hpp"
#include "hexapod/dds/ros_time.hpp"
#include "hexapod/dds/signal_watcher.hpp"
#include "hexapod/dds/waiter.hpp"
#include "process.hpp"

namespace {

using namespace std::chrono_literals;
namespace hd = hexapod::dds;
using eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
using eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
using eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
using eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
using eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
using eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;

std::string write_file(const std::string& stem, const std::string& text) {
  const std::string path = hd::test::temp_path(stem);
  std::ofstream(path) << text;
  return path;
}

hd::ContextOptions loopback_options() {
  hd::ContextOptions o;
  o.qos_file = HEXAPOD_DEFAULT_QOS_FILE;
  o.participant_profile = std::string(hd::profiles::kParticipantLoopback);
  o.domain_id = hd::test::random_domain();
  return o;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Names, RelativeNamesGoUnderTheNamespace) {
  EXPECT_EQ(hd::ros_topic("hexapod", "joint_states"), "rt/hexapod/joint_states");
  EXPECT_EQ(hd::ros_topic("/hexapod", "joint_states"), "rt/hexapod/joint_states");
  EXPECT_EQ(hd::ros_topic("robots/r2", "imu"), "rt/robots/r2/imu");
  EXPECT_EQ(hd::ros_topic("", "imu"), "rt/imu");
}

TEST(Names, AbsoluteNamesIgnoreTheNamespace) {
  EXPECT_EQ(hd::ros_topic("hexapod", "/diagnostics"), "rt/diagnostics");
  EXPECT_EQ(hd::ros_topic("hexapod", hd::topics::kDiagnostics), "rt/diagnostics");
}

TEST(Names, InvalidNamesAreRejected) {
  for (const char* bad : {"", "/", "a//b", "a/", "1abc", "a-b", "a b", "ä"}) {
    EXPECT_THROW(hd::ros_topic("hexapod", bad), hd::DdsError) << bad;
  }
  for (const char* bad_ns : {"a//b", "a/", "9lives", "x.y"}) {
    EXPECT_THROW(hd::ros_topic(bad_ns, "imu"), hd::DdsError) << bad_ns;
  }
}

TEST(Domain, ParsesValidIds) {
  EXPECT_EQ(hd::parse_domain_id("0"), 0u);
  EXPECT_EQ(hd::parse_domain_id(" 42 "), 42u);
  EXPECT_EQ(hd::parse_domain_id("232"), 232u);
}

TEST(Domain, RejectsBadIds) {
  for (const char* bad : {"", "abc", "-1", "233", "1e3", "4 2", "99999999999"}) {
    EXPECT_THROW(hd::parse_domain_id(bad), hd::DdsError) << bad;
  }
  EXPECT_NE(error_of([] { hd::parse_domain_id("abc"); }).find("'abc'"), std::string::npos);
}

TEST(Domain, ReadsRosDomainIdFromTheEnvironment) {
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(hd::domain_id_from_env(), 0u);
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(hd::domain_id_from_env(), 17u);
  ::setenv("ROS_DOMAIN_ID", "seventeen", 1);
  EXPECT_THROW(hd::domain_id_from_env(), hd::DdsError);
  ::unsetenv("ROS_DOMAIN_ID");
}

TEST(Domain, NamesADomainWhosePortsLieInTheEphemeralRange) {
  const hd::PortRange linux_default{32768, 60999};
  EXPECT_EQ(hd::domain_ports(0).first, 7400u);
  EXPECT_EQ(hd::domain_ports(101).last, 32899u);  // 101 ends above 32768, but its participants use the lowest ports
  EXPECT_EQ(hd::ephemeral_overlap(100, linux_default), "");
  EXPECT_EQ(hd::ephemeral_overlap(215, linux_default), "");
  EXPECT_EQ(hd::ephemeral_overlap(232, linux_default), "");
  const std::string why = hd::ephemeral_overlap(150, linux_default);
  EXPECT_NE(why.find("UDP ports 44900-45149"), std::string::npos) << why;
  EXPECT_NE(why.find("32768-60999"), std::string::npos) << why;
  EXPECT_EQ(hd::ephemeral_overlap(150, std::nullopt), "");  // unreadable: no claim
}

TEST(RosTime, SplitsLikeRos2) {
  auto t = hd::to_ros_time(std::chrono::nanoseconds(-1'700'000'000));
  EXPECT_EQ(t.sec(), -2);
  EXPECT_EQ(t.nanosec(), 300'000'000u);
  t = hd::to_ros_time(std::chrono::nanoseconds(1'700'000'000));
  EXPECT_EQ(t.sec(), 1);
  EXPECT_EQ(t.nanosec(), 700'000'000u);
  EXPECT_EQ(hd::to_nanoseconds(t).count(), 1'700'000'000);
}

TEST(RosTime, NowFollowsTheSystemClock) {
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  const auto stamp = hd::to_nanoseconds(hd::ros_now());
  const auto after = std::chrono::system_clock::now().time_since_epoch();
  EXPECT_LE(std::chrono::duration_cast<std::chrono::nanoseconds>(before), stamp);
  EXPECT_LE(stamp, std::chrono::duration_cast<std::chrono::nanoseconds>(after));
}

TEST(RateLimitedLog, OneMessagePerIntervalCountingTheRest) {
  hd::RateLimitedLog log(1s);
  const auto t0 = std::chrono::steady_clock::time_point{} + 100s;
  std::uint64_t suppressed = 99;
  EXPECT_TRUE(log.allow(t0, &suppressed));
  EXPECT_EQ(suppressed, 0u);
  for (int i = 1; i <= 49; ++i) EXPECT_FALSE(log.allow(t0 + i * 20ms, &suppressed));  // one per 20 ms period
  EXPECT_TRUE(log.allow(t0 + 1s, &suppressed));
  EXPECT_EQ(suppressed, 49u);
  EXPECT_FALSE(log.allow(t0 + 1500ms, &suppressed));
  EXPECT_TRUE(log.allow(t0 + 2500ms, &suppressed));
  EXPECT_EQ(suppressed, 1u);
}

TEST(QosFile, MissingFileIsAClearError) {
  const std::string msg = error_of([] { hd::check_qos_file("/nonexistent/hexapod_qos.xml"); });
  EXPECT_NE(msg.find("'/nonexistent/hexapod_qos.xml' does not exist"), std::string::npos) << msg;
  auto options = loopback_options();
  options.qos_file = "/nonexistent/hexapod_qos.xml";
  EXPECT_THROW(hd::Context{options}, hd::QosFileError);
}

TEST(QosFile, MalformedXmlNamesFileAndLine) {
  // An element left open: tinyxml2 reports the line where the unclosed element starts.
  const std::string path = write_file("malformed.xml",
                                      "<?xml version=\"1.0\"?>\n<dds>\n  <profiles>\n    <participant profile_name=\"p\">\n"
                                      "  </profiles>\n</dds>\n");
  const std::string msg = error_of([&] { hd::check_qos_file(path); });
  EXPECT_NE(msg.find("'" + path + "' is not well-formed XML: line 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("participant"), std::string::npos) << msg;
  auto options = loopback_options();
  options.qos_file = path;
  const std::string ctx_msg = error_of([&] { hd::Context context(options); });
  EXPECT_NE(ctx_msg.find("line 4"), std::string::npos) << ctx_msg;
  ::unlink(path.c_str());
}

TEST(QosFile, BadAttributeNamesItsLine) {
  const std::string path = write_file("attribute.xml",
                                      "<?xml version=\"1.0\"?>\n<dds>\n<profiles>\n\n<participant profile_name=p/>\n"
                                      "</profiles>\n</dds>\n");
  const std::string msg = error_of([&] { hd::check_qos_file(path); });
  EXPECT_NE(msg.find("'" + path + "' is not well-formed XML: line 5"), std::string::npos) << msg;
  ::unlink(path.c_str());
}

TEST(QosFile, WellFormedButRejectedByFastDdsIsAnError) {
  // <historyQos> under <qos>: tinyxml2 is happy, Fast DDS refuses the whole file.
  const std::string path = write_file("rejected.xml", R"(<?xml version="1.0"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name="hexapod_participant_loopback"><rtps/></participant>
  <data_writer profile_name="w"><qos><historyQos><kind>KEEP_LAST</kind></historyQos></qos></data_writer>
</profiles></dds>
)");
  auto options = loopback_options();
  options.qos_file = path;
  const std::string msg = error_of([&] { hd::Context context(options); });
  EXPECT_NE(msg.find("Fast DDS rejected QoS profile file '" + path + "'"), std::string::npos) << msg;
  ::unlink(path.c_str());
}

TEST(QosFile, NoProfilesElementIsAnError) {
  const std::string path = write_file("empty.xml", "<?xml version=\"1.0\"?>\n<dds/>\n");
  const std::string msg = error_of([&] { hd::check_qos_file(path); });
  EXPECT_NE(msg.find("has no <dds><profiles> element"), std::string::npos) << msg;
  ::unlink(path.c_str());
}

TEST(Context, MissingParticipantProfileListsTheAvailableOnes) {
  auto options = loopback_options();
  options.participant_profile = "no_such_participant";
  const std::string msg = error_of([&] { hd::Context context(options); });
  EXPECT_NE(msg.find("no <participant> profile 'no_such_participant'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hexapod_participant_loopback"), std::string::npos) << msg;
}

TEST(Context, MissingEndpointProfileIsAnError) {
  hd::Context context(loopback_options());
  const std::string msg = error_of([&] {
    context.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates, "no_such_writer");
  });
  EXPECT_NE(msg.find("no <data_writer> profile 'no_such_writer'"), std::string::npos) << msg;
  const std::string rmsg = error_of([&] {
    context.create_reader<sensor_msgs::msg::JointState>(hd::topics::kJointStates, "no_such_reader");
  });
  EXPECT_NE(rmsg.find("no <data_reader> profile 'no_such_reader'"), std::string::npos) << rmsg;
}

TEST(Context, BadOptionsAreErrors) {
  auto options = loopback_options();
  options.deadline_scale = 0.0;
  EXPECT_THROW(hd::Context{options}, hd::DdsError);
  options.deadline_scale = std::nan("");
  EXPECT_THROW(hd::Context{options}, hd::DdsError);
  options = loopback_options();
  options.domain_id = 233;
  EXPECT_THROW(hd::Context{options}, hd::DdsError);
  options = loopback_options();
  options.ros_namespace = "bad//ns";
  EXPECT_THROW(hd::Context{options}, hd::DdsError);
  options = loopback_options();
  options.domain_id.reset();
  ::setenv("ROS_DOMAIN_ID", "300", 1);
  EXPECT_THROW(hd::Context{options}, hd::DdsError);
  ::unsetenv("ROS_DOMAIN_ID");
}

TEST(Context, SameTopicWithAnotherTypeIsAnError) {
  hd::Context context(loopback_options());
  context.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.writer);
  EXPECT_THROW(context.create_reader<sensor_msgs::msg::Imu>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader),
               hd::DdsError);
}

// Two Contexts made at once in one process (the experiment runner's --jobs 2): the profile file is
// loaded once; two concurrent loads made Fast DDS log "XMLPARSER Error ... other transport with the
// same id" for every transport.
TEST(Context, ASecondContextInOneProcessLogsNoProfileErrors) {
  using eprosima::fastdds::dds::Log;
  struct Errors : eprosima::fastdds::dds::LogConsumer {
    std::shared_ptr<std::vector<std::string>> seen = std::make_shared<std::vector<std::string>>();
    std::shared_ptr<std::mutex> mutex = std::make_shared<std::mutex>();
    void Consume(const Log::Entry& e) override {
      std::lock_guard<std::mutex> lock(*mutex);
      if (e.kind == Log::Kind::Error) seen->push_back(e.message);
    }
  };
  auto consumer = std::make_unique<Errors>();
  const auto seen = consumer->seen;
  const auto mutex = consumer->mutex;
  Log::RegisterConsumer(std::move(consumer));
  {  // at once, from two threads, as the runner's workers do
    const hd::ContextOptions oa = loopback_options(), ob = loopback_options();  // the leases: one thread
    std::unique_ptr<hd::Context> a, b;
    std::thread ta([&] { a = std::make_unique<hd::Context>(oa); });
    std::thread tb([&] { b = std::make_unique<hd::Context>(ob); });
    ta.join();
    tb.join();
  }
  Log::Flush();
  std::lock_guard<std::mutex> lock(*mutex);
  for (const auto& m : *seen) ADD_FAILURE() << "Fast DDS logged an error: " << m;
}

TEST(Context, TopicsAreMappedWithTheNamespace) {
  auto options = loopback_options();
  options.ros_namespace = "robot2";
  hd::Context context(options);
  auto w = context.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates,
                                                               hd::profiles::kSensorStream.writer);
  auto r = context.create_reader<diagnostic_msgs::msg::DiagnosticArray>(hd::topics::kDiagnostics,
                                                                       hd::profiles::kDiagnostics.reader);
  EXPECT_EQ(w.entity()->get_topic()->get_name(), "rt/robot2/joint_states");
  EXPECT_EQ(w.entity()->get_topic()->get_type_name(), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(r.entity()->get_topicdescription()->get_name(), "rt/diagnostics");
  EXPECT_EQ(context.topic_name("imu"), "rt/robot2/imu");
}

// The profiles, as Fast DDS loaded them: every policy the table of docs/topics-and-qos.md promises.
TEST(Profiles, GiveTheDocumentedQos) {
  hd::Context context(loopback_options());
  const auto T = hd::kDefaultLoopPeriod;
  struct Expect {
    hd::EndpointProfile profile;
    bool writer_reliable, reader_reliable;
    bool transient_local;
    std::int32_t writer_depth, reader_depth;  // 0: KEEP_ALL, bounded by resource limits
    std::chrono::nanoseconds writer_deadline, reader_deadline;  // 0: infinite
  };
  const Expect expectations[] = {
      {hd::profiles::kSensorStream, true, false, false, 1, 1, 2 * T, 3 * T},  // REP-2003: reliable driver
      {hd::profiles::kCommandStream, false, false, false, 1, 4, 2 * T, 3 * T},
      {hd::profiles::kGaitCommand, true, true, true, 1, 0, 0ns, 0ns},
      {{hd::profiles::kGaitCommandQueueWriter, hd::profiles::kGaitCommand.reader}, true, true, true, 0, 0, 0ns, 0ns},
      {hd::profiles::kState, true, true, true, 1, 1, 0ns, 0ns},
      {hd::profiles::kStability, true, true, true, 50, 0, 0ns, 0ns},
      {hd::profiles::kDiagnostics, true, true, true, 1, 16, 0ns, 0ns},  // reader: a topic shared by every robot
      {{hd::profiles::kLatchedWriter, hd::profiles::kState.reader}, true, true, true, 1, 1, 0ns, 0ns},
      {{hd::profiles::kTfWriter, hd::profiles::kVolatileRecordReader}, true, true, false, 100, 0, 0ns, 0ns},
      {{hd::profiles::kMarkersWriter, hd::profiles::kVolatileRecordReader}, true, true, false, 1, 0, 0ns, 0ns},
  };
  int k = 0;
  for (const auto& e : expectations) {
    SCOPED_TRACE(std::string(e.profile.writer));
    const std::string topic = "profile_check_" + std::to_string(k++);
    auto w = context.create_writer<std_msgs::msg::Header>(topic, e.profile.writer);
    auto r = context.create_reader<std_msgs::msg::Header>(topic, e.profile.reader);
    const auto wq = w.entity()->get_qos();
    const auto rq = r.entity()->get_qos();
    const auto kind = [](bool reliable) { return reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS; };
    const auto durability = e.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
    EXPECT_EQ(wq.reliability().kind, kind(e.writer_reliable));
    EXPECT_EQ(rq.reliability().kind, kind(e.reader_reliable));
    EXPECT_EQ(wq.durability().kind, durability);
    EXPECT_EQ(rq.durability().kind, durability);
    for (const auto& [q, depth] : {std::pair{wq.history(), e.writer_depth}, std::pair{rq.history(), e.reader_depth}}) {
      EXPECT_EQ(q.kind, depth == 0 ? KEEP_ALL_HISTORY_QOS : KEEP_LAST_HISTORY_QOS);
      EXPECT_TRUE(depth == 0 || q.depth == depth) << q.depth;
    }
    const auto infinite = eprosima::fastrtps::c_TimeInfinite;
    if (e.writer_deadline == 0ns) {
      EXPECT_EQ(wq.deadline().period, infinite);
      EXPECT_EQ(rq.deadline().period, infinite);
    } else {
      EXPECT_EQ(wq.deadline().period.to_ns(), e.writer_deadline.count());
      // Readers ask 1 ms - 1 ns more, for Fast DDS's whole-millisecond timer (context.cpp).
      EXPECT_EQ(rq.deadline().period.to_ns(), e.reader_deadline.count() + 999'999);
    }
    EXPECT_EQ(wq.liveliness().kind, eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS);
    EXPECT_EQ(wq.liveliness().lease_duration, infinite);
    EXPECT_EQ(wq.publish_mode().kind, eprosima::fastdds::dds::SYNCHRONOUS_PUBLISH_MODE);
    EXPECT_EQ(wq.data_sharing().kind(), eprosima::fastdds::dds::OFF);
  }
}

// KEEP_ALL endpoints are bounded: a storm or a stalled reader cannot grow memory without limit.
TEST(Profiles, KeepAllEndpointsAreBounded) {
  hd::Context context(loopback_options());
  auto w = context.create_writer<std_msgs::msg::Header>("bounded_0", hd::profiles::kGaitCommandQueueWriter);
  auto r = context.create_reader<std_msgs::msg::Header>("bounded_0", hd::profiles::kGaitCommand.reader);
  auto rec = context.create_reader<std_msgs::msg::Header>("bounded_1", hd::profiles::kStability.reader);
  EXPECT_EQ(w.entity()->get_qos().resource_limits().max_samples, 64);
  EXPECT_EQ(r.entity()->get_qos().resource_limits().max_samples, 256);
  EXPECT_EQ(rec.entity()->get_qos().resource_limits().max_samples, 1000);
}

TEST(Profiles, DeadlineScaleMultipliesOnlyTheDeadline) {
  auto options = loopback_options();
  options.deadline_scale = 0.1;  // 500 Hz loop
  hd::Context context(options);
  auto w = context.create_writer<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.writer);
  auto r = context.create_reader<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader);
  EXPECT_EQ(w.entity()->get_qos().deadline().period.to_ns(), 4'000'000);
  EXPECT_EQ(r.entity()->get_qos().deadline().period.to_ns(), 6'000'000 + 999'999);  // see GiveTheDocumentedQos
  EXPECT_EQ(w.entity()->get_qos().reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.entity()->get_qos().reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(r.entity()->get_qos().history().depth, 1);
  auto g = context.create_writer<hexapod_msgs::msg::GaitCommand>(hd::topics::kGaitCommand, hd::profiles::kGaitCommand.writer);
  EXPECT_EQ(g.entity()->get_qos().deadline().period, eprosima::fastrtps::c_TimeInfinite);
}

TEST(Profiles, DefaultParticipantProfileLoads) {
  auto options = loopback_options();
  options.participant_profile = std::string(hd::profiles::kParticipant);
  hd::Context context(options);
  EXPECT_NE(context.participant(), nullptr);
  EXPECT_EQ(context.domain_id(), *options.domain_id);
}

TEST(Waiter, StopWakesAWaitingThread) {
  hd::Context context(loopback_options());
  auto r = context.create_reader<sensor_msgs::msg::JointState>(hd::topics::kJointStates, hd::profiles::kSensorStream.reader);
  hd::Waiter waiter;
  waiter.attach(r);
  EXPECT_EQ(waiter.wait(30ms), hd::WaitResult::kTimeout);
  std::thread stopper([&] {
    std::this_thread::sleep_for(50ms);
    waiter.stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(waiter.wait(10s), hd::WaitResult::kStopped);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  stopper.join();
  EXPECT_EQ(waiter.wait(10s), hd::WaitResult::kStopped);  // and stays stopped
}

TEST(Waiter, WakesOnDataInTheSameProcess) {
  hd::Context context(loopback_options());
  auto r = context.create_reader<hexapod_msgs::msg::GaitCommand>(hd::topics::kGaitCommand, hd::profiles::kGaitCommand.reader);
  auto w = context.create_writer<hexapod_msgs::msg::GaitCommand>(hd::topics::kGaitCommand, hd::profiles::kGaitCommand.writer);
  hd::Waiter waiter;
  waiter.attach(r);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  hexapod_msgs::msg::GaitCommand cmd;
  cmd.command_id(77);
  ASSERT_TRUE(w.write(cmd));
  ASSERT_EQ(waiter.wait(5s), hd::WaitResult::kData);
  hexapod_msgs::msg::GaitCommand got;
  eprosima::fastdds::dds::SampleInfo info;
  ASSERT_TRUE(r.take_latest(got, &info));
  EXPECT_EQ(got.command_id(), 77u);
  EXPECT_EQ(hd::sequence_number(info), 1u);
  EXPECT_FALSE(r.take_latest(got));
}

}  // namespace

namespace {

TEST(SignalWatcher, SigtermStopsTheWaiter) {
  std::atomic<int> got{0};
  hd::Waiter waiter;
  // Constructed before any Context, as in a service's main(), so DDS threads inherit the mask.
  hd::SignalWatcher watcher([&](int sig) {
    got = sig;
    waiter.stop();
  });
  hd::Context context(loopback_options());
  auto r = context.create_reader<sensor_msgs::msg::Imu>(hd::topics::kImu, hd::profiles::kSensorStream.reader);
  waiter.attach(r);
  std::thread killer([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::kill(::getpid(), SIGTERM);
  });
  EXPECT_EQ(waiter.wait(std::chrono::seconds(10)), hd::WaitResult::kStopped);
  killer.join();
  EXPECT_EQ(got.load(), SIGTERM);
}

}  // namespace
