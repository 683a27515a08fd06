#include "hexapod/record/replayer.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <thread>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "hexapod/dds/types.hpp"
#include "hexapod/mcap/reader.hpp"

namespace hexapod::record {

struct Replayer::Channel {
  virtual ~Channel() = default;
  // False when the payload does not deserialise as the channel's type.
  virtual bool publish(const std::uint8_t* data, std::size_t size) = 0;
  virtual int matched_readers() const = 0;
  ReplayCount count;
};

namespace {

template <class T>
struct Typed final : Replayer::Channel {
  using PubSub = typename dds::PubSubTypeOf<T>::type;
  explicit Typed(dds::Writer<T> w) : writer(w) {}
  bool publish(const std::uint8_t* data, std::size_t size) override {
    if (payload.max_size < size) payload.reserve(static_cast<std::uint32_t>(size));
    std::copy(data, data + size, payload.data);
    payload.length = static_cast<std::uint32_t>(size);
    payload.pos = 0;
    if (!type.deserialize(&payload, &sample)) return false;
    writer.write(sample);
    count.published += 1;
    return true;
  }
  int matched_readers() const override { return writer.status().matched_readers; }
  dds::Writer<T> writer;
  PubSub type;
  T sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload{4096};
};

using Factory = std::function<std::unique_ptr<Replayer::Channel>(dds::Context&, const std::string&, const std::string&)>;

template <class T>
Factory factory() {
  return [](dds::Context& ctx, const std::string& topic, const std::string& profile) {
    return std::make_unique<Typed<T>>(ctx.create_writer<T>(topic, profile));
  };
}

Factory factory_of(const std::string& type) {
  if (type == "sensor_msgs/msg/JointState") return factory<sensor_msgs::msg::JointState>();
  if (type == "sensor_msgs/msg/Imu") return factory<sensor_msgs::msg::Imu>();
  if (type == "hexapod_msgs/msg/JointCommand") return factory<hexapod_msgs::msg::JointCommand>();
  if (type == "hexapod_msgs/msg/SimTruth") return factory<hexapod_msgs::msg::SimTruth>();
  if (type == "hexapod_msgs/msg/GaitCommand") return factory<hexapod_msgs::msg::GaitCommand>();
  if (type == "hexapod_msgs/msg/StabilityState") return factory<hexapod_msgs::msg::StabilityState>();
  if (type == "hexapod_msgs/msg/GaitState") return factory<hexapod_msgs::msg::GaitState>();
  if (type == "hexapod_msgs/msg/GatewayStatus") return factory<hexapod_msgs::msg::GatewayStatus>();
  if (type == "diagnostic_msgs/msg/DiagnosticArray") return factory<diagnostic_msgs::msg::DiagnosticArray>();
  if (type == "std_msgs/msg/String") return factory<std_msgs::msg::String>();
  if (type == "tf2_msgs/msg/TFMessage") return factory<tf2_msgs::msg::TFMessage>();
  if (type == "visualization_msgs/msg/MarkerArray") return factory<visualization_msgs::msg::MarkerArray>();
  return {};
}

}  // namespace

Replayer::Replayer(const dds::ContextOptions& options, const std::string& path)
    : path_(path), ctx_(std::make_unique<dds::Context>(options)) {
  mcap::Reader reader(path);
  // Schema and channel records come before the first message that uses them: scan to the first
  // message (hexapod_record writes them all at the start), then from the summary if there is one.
  mcap::Message first;
  reader.next(first);
  auto channels = reader.channels();
  auto schemas = reader.schemas();
  if (auto summary = reader.read_summary()) {
    channels.insert(summary->channels.begin(), summary->channels.end());
    schemas.insert(summary->schemas.begin(), summary->schemas.end());
  }
  for (const auto& [id, ch] : channels) {
    const auto schema = schemas.find(ch.schema_id);
    if (schema == schemas.end()) throw std::runtime_error(path + ": channel " + ch.topic + " has no schema");
    const auto profile = ch.metadata.find("dds_writer_profile");
    if (profile == ch.metadata.end())
      throw std::runtime_error(path + ": channel " + ch.topic + " names no dds_writer_profile (not written by hexapod_record)");
    const Factory make = factory_of(schema->second.name);
    if (!make) throw std::runtime_error(path + ": channel " + ch.topic + ": type " + schema->second.name + " is not a hexapod topic type");
    if (by_id_.size() <= id) by_id_.resize(id + 1u, -1);
    by_id_[id] = static_cast<int>(channels_.size());
    channels_.push_back(make(*ctx_, ch.topic, profile->second));
    channels_.back()->count.topic = ch.topic;
  }
}

Replayer::~Replayer() {
  ctx_.reset();  // the writers' entities go first
}

bool Replayer::play(double rate, const std::atomic<bool>& stop) {
  if (!(rate > 0.0)) throw std::invalid_argument("replay rate must be > 0");
  mcap::Reader reader(path_);
  mcap::Message m;
  std::uint64_t t0 = 0;
  const auto w0 = std::chrono::steady_clock::now();
  bool started = false;
  while (!stop && reader.next(m)) {
    if (m.channel_id >= by_id_.size() || by_id_[m.channel_id] < 0) continue;
    // Paced by the writers' own clock (publish_time, the DDS source timestamp): reception times
    // bunch up when the recorder was descheduled, and a keep-last-1 reader would drop the bunch.
    const std::uint64_t at = m.publish_time != 0 ? m.publish_time : m.log_time;
    if (!started) {
      t0 = at;
      started = true;
    }
    const double offset_s = static_cast<double>(at - std::min(at, t0)) * 1e-9 / rate;
    const auto due = w0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(offset_s));
    // In slices, so that SIGTERM is answered within 50 ms however long the recording's gaps are.
    for (auto now = std::chrono::steady_clock::now(); !stop && now < due; now = std::chrono::steady_clock::now())
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(due - now, std::chrono::milliseconds(50)));
    if (stop) break;
    Channel& ch = *channels_[static_cast<std::size_t>(by_id_[m.channel_id])];
    if (!ch.publish(m.data, m.size))
      throw std::runtime_error(path_ + ": a message on " + ch.count.topic + " does not deserialise as its type: " +
                               dds::describe(dds::last_rejection()));
  }
  return !reader.status().truncated;
}

bool Replayer::wait_for_readers(std::chrono::milliseconds timeout, const std::atomic<bool>& stop,
                                const std::vector<std::string>& only) const {
  const auto wanted = [&](const Channel& c) { return only.empty() || std::find(only.begin(), only.end(), c.count.topic) != only.end(); };
  for (const auto end = std::chrono::steady_clock::now() + timeout; !stop && std::chrono::steady_clock::now() < end;) {
    bool all = true;
    for (const auto& c : channels_) all = all && (!wanted(*c) || c->matched_readers() > 0);
    if (all) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::vector<ReplayCount> Replayer::counts() const {
  std::vector<ReplayCount> out;
  for (const auto& c : channels_) out.push_back(c->count);
  return out;
}

}  // namespace hexapod::record
