#include "hexapod/record/mcap_recorder.hpp"

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <optional>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <spdlog/spdlog.h>

#include "hexapod/dds/types.hpp"
#include "hexapod/record/schema.hpp"

namespace hexapod::record {

namespace {

std::uint64_t ns(const eprosima::fastrtps::rtps::Time_t& t) {
  const std::int64_t v = t.to_ns();
  return v > 0 ? static_cast<std::uint64_t>(v) : 0;
}

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace

struct McapRecorder::Topic {
  virtual ~Topic() = default;
  virtual void drain() = 0;  // listener thread
  TopicCount count;
  std::uint16_t channel = 0;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::uint64_t> last_seq;
};

namespace {

template <class T>
struct Typed final : McapRecorder::Topic {
  using PubSub = typename dds::PubSubTypeOf<T>::type;
  std::function<void(Typed&)> on_data;
  std::optional<dds::Reader<T>> reader;
  std::atomic<bool> ready{false};  // reader set: callbacks may come before create_reader returns
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload{4096};
  std::vector<dds::Sample<T>> samples;
  std::vector<std::pair<std::size_t, eprosima::fastrtps::rtps::SampleIdentity>> rejected;
  void drain() override {
    if (ready.load(std::memory_order_acquire)) on_data(*this);
  }
};

}  // namespace

McapRecorder::McapRecorder(const dds::ContextOptions& options, mcap::Writer& out, const std::string& idl_dir)
    : out_(out), ctx_(std::make_unique<dds::Context>(options)) {
  dds::Context& ctx = *ctx_;
  namespace t = dds::topics;
  namespace p = dds::profiles;
  const auto add = [&](auto tag, std::string_view ros_name, const std::string& type_name, std::string_view profile,
                       std::string_view writer_profile) {
    using T = typename decltype(tag)::type;
    auto topic = std::make_unique<Typed<T>>();
    Typed<T>* raw = topic.get();
    std::string ros = ctx.topic_name(ros_name);
    if (ros.rfind("rt", 0) == 0) ros.erase(0, 2);  // "rt/hexapod/imu" -> "/hexapod/imu"
    raw->count.topic = ros;
    raw->count.type = type_name;
    {
      // Under the lock: the readers made for earlier topics are live, and their listener threads
      // write messages into the same chunk these records go into (a race that once left a chunk
      // with a zero opcode under ctest -j2).
      std::lock_guard<std::mutex> lock(mutex_);
      const std::uint16_t schema = out_.add_schema(type_name, "ros2idl", ros2idl_schema(idl_dir, type_name));
      // The robot's writer profile of the topic: hexapod_replay publishes with it.
      raw->channel = out_.add_channel(schema, ros, "cdr", {{"dds_writer_profile", std::string(writer_profile)}});
    }
    raw->on_data = [this](Typed<T>& s) {
      // Under the lock from the take on: two receive threads may drain one topic at once, and
      // s.samples is the topic's own buffer.
      std::lock_guard<std::mutex> lock(mutex_);
      s.samples.clear();
      // Sequence numbers in arrival order, rejected samples included: a dropped malformed sample
      // is counted as rejected, not as a gap.
      const auto sequence = [&s](const eprosima::fastrtps::rtps::SampleIdentity& id) {
        const std::uint64_t seq = id.sequence_number().to64long();
        auto [it, first] = s.last_seq.try_emplace(id.writer_guid(), seq);
        if (first) {
          s.count.writers += 1;
        } else {
          if (seq > it->second + 1) s.count.lost += seq - it->second - 1;
          it->second = seq;
        }
      };
      s.rejected.clear();  // each with the number of valid samples taken before it
      s.reader->take_all(s.samples, [&s](const eprosima::fastrtps::rtps::SampleIdentity& id) {
        s.rejected.emplace_back(s.samples.size(), id);
      });
      s.count.rejected += s.rejected.size();
      if (stopped_) return;
      std::size_t r = 0;
      for (std::size_t i = 0; i <= s.samples.size(); ++i) {
        for (; r < s.rejected.size() && s.rejected[r].first == i; ++r) sequence(s.rejected[r].second);
        if (i == s.samples.size()) break;
        auto& sample = s.samples[i];
        sequence(sample.info.sample_identity);
        if (!error_.empty()) continue;
        const std::uint32_t size = s.type.getSerializedSizeProvider(&sample.data)();
        if (s.payload.max_size < size) s.payload.reserve(size);
        if (!s.type.serialize(&sample.data, &s.payload)) {
          error_ = "cannot serialise a sample of " + s.count.topic;
          continue;
        }
        const std::uint64_t log_time = ns(sample.info.reception_timestamp);
        try {
          const std::uint64_t seq = sample.info.sample_identity.sequence_number().to64long();
          out_.write(s.channel, static_cast<std::uint32_t>(seq), log_time != 0 ? log_time : now_ns(),
                     ns(sample.info.source_timestamp), s.payload.data, s.payload.length);
          s.count.written += 1;
        } catch (const std::exception& e) {
          error_ = e.what();
        }
      }
    };
    dds::ReaderCallbacks callbacks;
    callbacks.on_data = [raw] { raw->drain(); };
    callbacks.on_writer_matched = [raw](const eprosima::fastrtps::rtps::GUID_t&, bool matched) {
      if (matched) spdlog::info("hexapod_record: {}: a writer matched", raw->count.topic);
    };
    {
      std::lock_guard<std::mutex> lock(mutex_);  // counts() reads topics_ under it
      topics_.push_back(std::move(topic));
    }
    raw->reader.emplace(ctx.create_reader<T>(ros_name, profile, std::move(callbacks)));
    raw->ready.store(true, std::memory_order_release);
    raw->drain();  // what arrived before the flag
  };
  // Best-effort streams through a deep best-effort reader, the reliable topics through a
  // reliable keep-all one: both match their writers' QoS (qos/hexapod_qos.xml).
  const std::string_view stream = p::kStreamRecordReader;
  const std::string_view reliable = p::kStability.reader;
  add(std::common_type<sensor_msgs::msg::JointState>{}, t::kJointStates, "sensor_msgs/msg/JointState", stream,
      p::kSensorStream.writer);
  add(std::common_type<sensor_msgs::msg::Imu>{}, t::kImu, "sensor_msgs/msg/Imu", stream, p::kSensorStream.writer);
  add(std::common_type<hexapod_msgs::msg::JointCommand>{}, t::kJointCommands, "hexapod_msgs/msg/JointCommand", stream,
      p::kCommandStream.writer);
  add(std::common_type<hexapod_msgs::msg::SimTruth>{}, t::kSimTruth, "hexapod_msgs/msg/SimTruth", stream,
      p::kSensorStream.writer);
  add(std::common_type<hexapod_msgs::msg::GaitCommand>{}, t::kGaitCommand, "hexapod_msgs/msg/GaitCommand", reliable,
      p::kGaitCommand.writer);
  add(std::common_type<hexapod_msgs::msg::StabilityState>{}, t::kStability, "hexapod_msgs/msg/StabilityState", reliable,
      p::kStability.writer);
  add(std::common_type<hexapod_msgs::msg::GaitState>{}, t::kGaitState, "hexapod_msgs/msg/GaitState", reliable,
      p::kState.writer);
  add(std::common_type<hexapod_msgs::msg::GatewayStatus>{}, t::kGatewayStatus, "hexapod_msgs/msg/GatewayStatus", reliable,
      p::kState.writer);
  add(std::common_type<diagnostic_msgs::msg::DiagnosticArray>{}, t::kDiagnostics, "diagnostic_msgs/msg/DiagnosticArray",
      reliable, p::kDiagnostics.writer);
  // hexapod_state_publisher's topics, so a recording opens in Foxglove's 3D panel as the live robot.
  add(std::common_type<std_msgs::msg::String>{}, t::kRobotDescription, "std_msgs/msg/String", reliable, p::kLatchedWriter);
  add(std::common_type<tf2_msgs::msg::TFMessage>{}, t::kTfStatic, "tf2_msgs/msg/TFMessage", reliable, p::kLatchedWriter);
  add(std::common_type<tf2_msgs::msg::TFMessage>{}, t::kTf, "tf2_msgs/msg/TFMessage", p::kVolatileRecordReader, p::kTfWriter);
  add(std::common_type<visualization_msgs::msg::MarkerArray>{}, t::kStabilityMarkers, "visualization_msgs/msg/MarkerArray",
      p::kVolatileRecordReader, p::kMarkersWriter);
}

McapRecorder::~McapRecorder() = default;

void McapRecorder::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopped_ || !error_.empty()) return;
  try {
    out_.flush();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void McapRecorder::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
}

std::vector<TopicCount> McapRecorder::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TopicCount> out;
  for (const auto& t : topics_) out.push_back(t->count);
  return out;
}

std::string McapRecorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace hexapod::record
