#include "hexapod/dds/context.hpp"
#include "hexapod/dds/fastdds_log.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>
#include <string>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/Token.h>

#include <spdlog/spdlog.h>

#include "hexapod/dds/domain.hpp"
#include "hexapod/dds/error.hpp"
#include "hexapod/dds/qos_file.hpp"
#include "hexapod/dds/shm_clean.hpp"

namespace hexapod::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;
using eprosima::fastdds::dds::StatusMask;

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// Throws a DdsError naming the profiles the file does have when `name` is not among them.
void require_profile(const std::string& file, std::string_view kind, std::string_view name) {
  const auto names = profile_names(file, kind);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    throw DdsError("QoS profile file '" + file + "' has no <" + std::string(kind) + "> profile '" +
                   std::string(name) + "' (it has: " + join(names) + ")");
  }
}

eprosima::fastrtps::Duration_t scaled(const eprosima::fastrtps::Duration_t& period, double scale) {
  if (period == eprosima::fastrtps::c_TimeInfinite) return period;
  return eprosima::fastrtps::Duration_t(static_cast<double>(period.to_ns()) * 1e-9 * scale);
}

// Fast DDS 2.9 arms a reader's deadline timer for the time left truncated to whole milliseconds
// (DataReaderImpl::deadline_timer_reschedule, duration_cast<milliseconds>), so a miss fired up to
// 1 ms before the deadline: 5 of 6 ms at 500 Hz, 2 of 3 at 1 kHz (docs/stalls.md). Asking for
// 1 ms - 1 ns more makes the truncated timer fire at the deadline, never before it. A longer
// requested deadline only widens what it matches (offered <= requested).
eprosima::fastrtps::Duration_t armed_as_asked(const eprosima::fastrtps::Duration_t& period) {
  if (period == eprosima::fastrtps::c_TimeInfinite) return period;
  const std::int64_t ns = static_cast<std::int64_t>(period.to_ns()) + 999'999;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000), static_cast<std::uint32_t>(ns % 1'000'000'000));
}


// Loads a profile file once per process (later calls return the first load's result at once);
// the lock makes a second Context wait until the first load is done.
bool load_profiles_once(DomainParticipantFactory* factory, const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
  const std::string key = ec ? file : canonical.string();
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(key) > 0) return true;
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) return false;
  loaded.insert(key);
  return true;
}

}  // namespace

Context::Context(ContextOptions options) : options_(std::move(options)) {
  install_fastdds_log();
  if (!std::isfinite(options_.deadline_scale) || options_.deadline_scale <= 0.0) {
    throw DdsError("deadline scale must be a finite number > 0, got " + std::to_string(options_.deadline_scale));
  }
  // Validates the namespace once, so later errors are about topic names only.
  (void)resolve_ros_name(options_.ros_namespace, "x");
  domain_id_ = options_.domain_id ? *options_.domain_id : domain_id_from_env();
  if (domain_id_ > kMaxDomainId) {
    throw DdsError("domain id " + std::to_string(domain_id_) + " is out of range (0.." +
                   std::to_string(kMaxDomainId) + ")");
  }

  if (const std::string why = ephemeral_overlap(domain_id_, ephemeral_ports()); !why.empty()) spdlog::warn("{}", why);

  check_qos_file(options_.qos_file);  // missing / malformed: error with the file and line
  require_profile(options_.qos_file, "participant", options_.participant_profile);

  // What kill -9 of an earlier participant left (tests/system/test_kill_storm.cpp).
  if (const int n = remove_stale_shm_segments(); n > 0)
    spdlog::info("removed {} shared-memory segment(s) of dead Fast DDS participants from /dev/shm", n);

  auto* factory = DomainParticipantFactory::get_instance();
  // Once per file and process, under a lock: two Contexts made at once (the experiment runner's
  // --jobs 2) loaded it concurrently, and Fast DDS logged an XMLPARSER error for every transport.
  if (!load_profiles_once(factory, options_.qos_file)) {
    throw QosFileError("Fast DDS rejected QoS profile file '" + options_.qos_file +
                       "' (well-formed XML, but an element or value Fast DDS 2.9 does not accept; "
                       "see its log above)");
  }
  if (options_.security) {
    // Fast DDS would say only "initialization error"
    for (const auto& w : check_security_files(*options_.security)) spdlog::warn("DDS-Security: {}", w);
  }
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot read participant profile '" + options_.participant_profile + "'");
  }
  // check_qos_file() refused dds.sec.* in the file; a second line of defence, whatever file Fast
  // DDS took the profile from, before the nine of --secure are added.
  for (const auto& p : qos.properties().properties()) {
    if (p.name().rfind(kSecurityPropertyPrefix, 0) == 0)
      throw QosFileError("participant profile '" + options_.participant_profile + "' sets DDS-Security property '" +
                         p.name() + "'; security is configured only by --secure DIR (docs/security.md)");
  }
  if (options_.security) {
    for (const auto& [name, value] : security_properties(*options_.security)) qos.properties().properties().emplace_back(name, value);
  }
  if (!options_.participant_name.empty()) qos.name(options_.participant_name);
  // Only participant discovery goes to the listener (it is not masked); every entity status
  // stays with the entity's own listener.
  participant_ = factory->create_participant(domain_id_, qos, &directory_, StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create DomainParticipant on domain " + std::to_string(domain_id_) + " with profile '" +
                   options_.participant_profile + "' from '" + options_.qos_file + "'");
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    destroy();
    throw DdsError("cannot create the Publisher/Subscriber of participant '" + options_.participant_profile + "'");
  }
}

Context::~Context() { destroy(); }

void ParticipantDirectory::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* /*participant*/,
                                                    eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& prefix = info.info.m_guid.guidPrefix;
  if (info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT) {
    Peer& p = peers_[prefix];
    p.name = info.info.m_participantName.to_string();
#if HAVE_SECURITY
    // A secured peer is discovered once authenticated, its identity token with it.
    const std::string* sn =
        eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(info.info.identity_token_, "dds.cert.sn");
    p.subject = sn != nullptr ? *sn : std::string();
#endif
  } else if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    peers_.erase(prefix);
  }
}

std::string ParticipantDirectory::name(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = peers_.find(prefix);
  return it == peers_.end() ? std::string() : it->second.name;
}

std::string ParticipantDirectory::subject(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = peers_.find(prefix);
  return it == peers_.end() ? std::string() : it->second.subject;
}

std::string Context::describe_writer(const eprosima::fastrtps::rtps::GUID_t& writer) const {
  std::ostringstream d;
  d << writer;
  const std::string name = directory_.name(writer.guidPrefix), subject = directory_.subject(writer.guidPrefix);
  if (!name.empty() || !subject.empty()) {
    d << " (";
    if (!name.empty()) d << "participant '" << name << "'";
    if (!subject.empty()) d << (name.empty() ? "" : ", ") << "subject '" << subject << "'";
    d << ")";
  }
  return d.str();
}

void Context::destroy() noexcept {
  if (participant_ == nullptr) return;
  // Writers, readers, publisher, subscriber and topics, then the participant; listeners after.
  (void)participant_->delete_contained_entities();
  (void)DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

std::string Context::why_no_entity(std::string_view action, const std::string& topic) const {
  if (!options_.security) return "inconsistent QoS in '" + options_.qos_file + "'?";
  return "identity '" + options_.security->identity + "' may not " + std::string(action) + " " + topic + " in '" +
         options_.security->permissions + "', or inconsistent QoS in '" + options_.qos_file + "'";
}

std::string Context::topic_name(std::string_view ros_name) const { return ros_topic(options_.ros_namespace, ros_name); }

std::vector<WriterRejections> Context::rejections() const {
  std::vector<WriterRejections> out;
  for (const auto& l : reader_listeners_) {
    auto r = l->rejections();
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

eprosima::fastdds::dds::Topic* Context::topic_for(std::string_view ros_name, eprosima::fastdds::dds::TypeSupport type) {
  const std::string name = topic_name(ros_name);
  const std::string type_name = type.get_type_name();
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw DdsError("topic " + name + " already has type " + it->second->get_type_name() + ", not " + type_name);
    }
    return it->second;
  }
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type_name);
  }
  auto* topic = participant_->create_topic(name, type_name, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic " + name + " of type " + type_name);
  topics_.emplace(name, topic);
  return topic;
}

eprosima::fastdds::dds::DataWriter* Context::create_writer_entity(std::string_view ros_name,
                                                                  eprosima::fastdds::dds::TypeSupport type,
                                                                  std::string_view profile, WriterListener* listener) {
  require_profile(options_.qos_file, "data_writer", profile);
  auto* topic = topic_for(ros_name, type);
  const std::string profile_name(profile);
  const StatusMask mask = StatusMask::offered_deadline_missed() << StatusMask::publication_matched();
  eprosima::fastdds::dds::DataWriter* writer = nullptr;
  if (options_.deadline_scale == 1.0) {
    writer = publisher_->create_datawriter_with_profile(topic, profile_name, listener, mask);
  } else {
    eprosima::fastdds::dds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile_name, qos) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot read data_writer profile '" + profile_name + "'");
    }
    qos.deadline().period = scaled(qos.deadline().period, options_.deadline_scale);
    writer = publisher_->create_datawriter(topic, qos, listener, mask);
  }
  if (writer == nullptr) {
    throw DdsError("cannot create DataWriter on " + topic->get_name() + " with profile '" + profile_name + "' (" +
                   why_no_entity("publish", topic->get_name()) + ")");
  }
  return writer;
}

eprosima::fastdds::dds::DataReader* Context::create_reader_entity(std::string_view ros_name,
                                                                  eprosima::fastdds::dds::TypeSupport type,
                                                                  std::string_view profile, ReaderListener* listener) {
  require_profile(options_.qos_file, "data_reader", profile);
  auto* topic = topic_for(ros_name, type);
  const std::string profile_name(profile);
  StatusMask mask = StatusMask::requested_deadline_missed() << StatusMask::sample_lost()
                    << StatusMask::subscription_matched();
  // Data-available goes to the listener only when asked for; otherwise a Waiter sees it.
  if (listener->wants_data_callback()) mask << StatusMask::data_available();
  eprosima::fastdds::dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile_name, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot read data_reader profile '" + profile_name + "'");
  }
  qos.deadline().period = armed_as_asked(scaled(qos.deadline().period, options_.deadline_scale));
  auto* reader = subscriber_->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr) {
    throw DdsError("cannot create DataReader on " + topic->get_name() + " with profile '" + profile_name + "' (" +
                   why_no_entity("subscribe", topic->get_name()) + ")");
  }
  return reader;
}

}  // namespace hexapod::dds
