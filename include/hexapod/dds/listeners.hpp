// Listeners that count what a control loop must know about its endpoints: missed deadlines, lost
// samples, matched peers. They run in Fast DDS's listener thread; counters are atomics the loop
// reads without locking, callbacks must be short and must not block.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/rtps/common/Guid.h>

#include "hexapod/dds/checked_type.hpp"
#include "hexapod/dds/event_log.hpp"
#include "hexapod/dds/rate_limited_log.hpp"

namespace hexapod::dds {

struct ReaderStatus {
  std::uint64_t deadline_missed = 0;  // requested deadline misses since creation
  std::uint64_t samples_lost = 0;     // samples the middleware knows were lost
  std::int32_t matched_writers = 0;   // currently matched writers
  std::uint64_t samples_rejected = 0; // malformed samples dropped (hexapod/dds/checked_type.hpp)
};

// Malformed samples from one writer of one topic.
struct WriterRejections {
  std::string topic;                    // DDS topic, "rt/hexapod/cmd_vel"
  std::string writer;                   // its GUID, "01.0f.<prefix>|0.0.1.3"
  std::string participant;              // the writer's participant name, "" when unknown
  std::uint64_t count = 0;
  std::uint64_t by_kind[kRejectionKinds] = {};
  Rejection last = Rejection::kNone;
};

struct ReaderCallbacks {
  // A requested deadline passed without a sample; argument: total misses so far.
  std::function<void(std::uint64_t)> on_deadline_missed;
  // Samples were lost; argument: total lost so far.
  std::function<void(std::uint64_t)> on_sample_lost;
  // Data arrived. When set, data-available events go to this callback instead of a Waiter: do not
  // also attach the reader to a Waiter.
  std::function<void()> on_data;
  // A writer matched (true) or left (false); its GUID. Listener thread: keep it short.
  std::function<void(const eprosima::fastrtps::rtps::GUID_t&, bool)> on_writer_matched;
};

class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // events: where deadline misses are also logged with their time (nullptr: counted only).
  ReaderListener(std::string topic, ReaderCallbacks callbacks, EventLog* events = nullptr);

  ReaderStatus status() const;
  bool wants_data_callback() const { return static_cast<bool>(callbacks_.on_data); }

  // A sample taken from `writer` was malformed and dropped: counted per writer and kind, logged at
  // most once a second. Any thread.
  void rejected(const eprosima::fastrtps::rtps::GUID_t& writer, Rejection why);
  std::vector<WriterRejections> rejections() const;
  // Names a writer's participant in the rejection log (the Context's participant directory).
  void set_participant_names(std::function<std::string(const eprosima::fastrtps::rtps::GuidPrefix_t&)> names) {
    names_ = std::move(names);
  }

  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

 private:
  std::string topic_;
  ReaderCallbacks callbacks_;
  EventLog* events_;
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> samples_lost_{0};
  std::atomic<std::int32_t> matched_{0};
  RateLimitedLog deadline_log_;
  std::atomic<std::uint64_t> rejected_{0};
  mutable std::mutex rejections_mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, WriterRejections> rejections_;
  RateLimitedLog rejection_log_;
  std::function<std::string(const eprosima::fastrtps::rtps::GuidPrefix_t&)> names_;
};

struct WriterStatus {
  std::uint64_t deadline_missed = 0;  // offered deadline misses (this writer wrote too late)
  std::uint64_t deadline_early_reports = 0;  // Fast DDS reported a miss before the deadline had passed
  std::int32_t matched_readers = 0;
};

class WriterListener final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterListener(std::string topic, EventLog* events = nullptr);

  WriterStatus status() const;
  // Before each write: keeps its time, against which a reported offered miss is checked; with an
  // event log, a gap since the last write longer than the deadline is logged as "write_gap".
  void writing(eprosima::fastdds::dds::DataWriter* writer);

  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter* writer,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override;
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& info) override;

 private:
  std::string topic_;
  EventLog* events_;
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> early_reports_{0};
  std::atomic<std::int32_t> matched_{0};
  std::atomic<std::int64_t> last_write_ns_{0};
  std::atomic<std::int64_t> deadline_ns_{-1};  // read from the QoS at the first write
  RateLimitedLog deadline_log_;
};

}  // namespace hexapod::dds
