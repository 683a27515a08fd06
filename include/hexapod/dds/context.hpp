// One DDS participant with its publisher, subscriber, topics, writers and readers, configured by
// name from the QoS profile file. Every service builds one in its constructor:
//
//   hexapod::dds::ContextOptions options;
//   options.qos_file = "qos/hexapod_qos.xml";
//   hexapod::dds::Context dds(options);
//   auto states = dds.create_writer<sensor_msgs::msg::JointState>(
//       hexapod::dds::topics::kJointStates, hexapod::dds::profiles::kSensorStream.writer);
//
// The constructor and create_* throw DdsError / QosFileError with a clear message on any failure
// (missing or malformed file, unknown profile, bad ROS_DOMAIN_ID, any entity Fast DDS returns null
// for); main() reports it and exits non-zero. The destructor deletes every contained entity.
//
// With `security` set, the participant gets the nine dds.sec.* properties of DDS-Security on top of
// its profile, after check_security_files() has found no problem (hexapod/dds/security.hpp).
//
// QoS come from the profiles only. The one field code touches is the deadline period, multiplied
// by deadline_scale (the services' --deadline-scale option) when it is not 1.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "hexapod/dds/error.hpp"
#include "hexapod/dds/listeners.hpp"
#include "hexapod/dds/names.hpp"
#include "hexapod/dds/profiles.hpp"
#include "hexapod/dds/reader.hpp"
#include "hexapod/dds/security.hpp"
#include "hexapod/dds/types.hpp"
#include "hexapod/dds/writer.hpp"

namespace hexapod::dds {

struct ContextOptions {
  std::string qos_file;                                         // e.g. qos/hexapod_qos.xml
  std::string participant_profile{profiles::kParticipant};     // <participant profile_name=...>
  std::optional<std::uint32_t> domain_id;                       // unset: ROS_DOMAIN_ID, default 0
  double deadline_scale = 1.0;                                  // finite, > 0
  std::string ros_namespace{kDefaultNamespace};                 // for relative topic names
  std::optional<SecurityFiles> security;                        // unset: no DDS-Security
  std::string participant_name;                                 // empty: the profile's
  EventLog* event_log = nullptr;                                // deadline misses with their time
};

// The participants discovered on the domain, by GUID prefix (participant listener): their names
// and, when secured, the subject of their identity certificate. Fast DDS 2.9 gives the subject
// only as the "dds.cert.sn" property of the peer's IdentityToken (PKI-DH) in its discovery data.
class ParticipantDirectory final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  // "" when unknown.
  std::string name(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;
  // "" when unknown or unsecured.
  std::string subject(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const;

 private:
  struct Peer {
    std::string name, subject;
  };
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, Peer> peers_;
};

class Context {
 public:
  explicit Context(ContextOptions options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  template <class T>
  Writer<T> create_writer(std::string_view ros_name, std::string_view profile) {
    auto listener = std::make_unique<WriterListener>(topic_name(ros_name), options_.event_log);
    auto* entity = create_writer_entity(ros_name, make_type<T>(), profile, listener.get());
    auto* raw = listener.get();
    writer_listeners_.push_back(std::move(listener));
    return Writer<T>(entity, raw);
  }

  template <class T>
  Reader<T> create_reader(std::string_view ros_name, std::string_view profile, ReaderCallbacks callbacks = {}) {
    auto listener = std::make_unique<ReaderListener>(topic_name(ros_name), std::move(callbacks), options_.event_log);
    listener->set_participant_names([this](const eprosima::fastrtps::rtps::GuidPrefix_t& p) { return directory_.name(p); });
    auto* entity = create_reader_entity(ros_name, make_type<T>(), profile, listener.get());
    auto* raw = listener.get();
    reader_listeners_.push_back(std::move(listener));
    return Reader<T>(entity, raw);
  }

  // DDS topic name of a ROS name in this context's namespace ("rt/hexapod/joint_states").
  std::string topic_name(std::string_view ros_name) const;

  std::uint32_t domain_id() const { return domain_id_; }
  double deadline_scale() const { return options_.deadline_scale; }
  const ContextOptions& options() const { return options_; }
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  // Malformed samples dropped by this participant's readers, per topic and writer.
  std::vector<WriterRejections> rejections() const;
  // Name of a discovered participant (or this one), "" when unknown.
  std::string participant_name(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const { return directory_.name(prefix); }
  // Who sent a sample, for the logs that say who commanded: "<writer GUID> (participant '<name>',
  // subject '<certificate subject>')", each part only when known. The GUID's first 12 bytes are
  // its participant's.
  std::string describe_writer(const eprosima::fastrtps::rtps::GUID_t& writer) const;

 private:
  template <class T>
  static eprosima::fastdds::dds::TypeSupport make_type() {
    return eprosima::fastdds::dds::TypeSupport(new typename PubSubTypeOf<T>::type());
  }

  eprosima::fastdds::dds::Topic* topic_for(std::string_view ros_name, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* create_writer_entity(std::string_view ros_name,
                                                           eprosima::fastdds::dds::TypeSupport type,
                                                           std::string_view profile, WriterListener* listener);
  eprosima::fastdds::dds::DataReader* create_reader_entity(std::string_view ros_name,
                                                           eprosima::fastdds::dds::TypeSupport type,
                                                           std::string_view profile, ReaderListener* listener);
  void destroy() noexcept;
  // Likely cause of a null writer/reader: the permissions (when secured) or the QoS.
  std::string why_no_entity(std::string_view action, const std::string& topic) const;

  ContextOptions options_;
  ParticipantDirectory directory_;  // outlives the participant
  std::uint32_t domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  // Listeners outlive their entities: entities are deleted first, in destroy().
  std::vector<std::unique_ptr<WriterListener>> writer_listeners_;
  std::vector<std::unique_ptr<ReaderListener>> reader_listeners_;
};

}  // namespace hexapod::dds
