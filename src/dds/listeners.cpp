#include "hexapod/dds/listeners.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <utility>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <fastdds/rtps/common/InstanceHandle.h>

namespace hexapod::dds {

namespace {
std::int64_t to_ns(const eprosima::fastrtps::Duration_t& d) {
  return static_cast<std::int64_t>(d.seconds) * 1'000'000'000 + static_cast<std::int64_t>(d.nanosec);
}
}  // namespace

ReaderListener::ReaderListener(std::string topic, ReaderCallbacks callbacks, EventLog* events)
    : topic_(std::move(topic)), callbacks_(std::move(callbacks)), events_(events) {}

ReaderStatus ReaderListener::status() const {
  ReaderStatus s;
  s.deadline_missed = deadline_missed_.load();
  s.samples_lost = samples_lost_.load();
  s.matched_writers = matched_.load();
  s.samples_rejected = rejected_.load();
  return s;
}

void ReaderListener::rejected(const eprosima::fastrtps::rtps::GUID_t& writer, Rejection why) {
  const auto total = rejected_.fetch_add(1) + 1;
  std::string who;
  std::uint64_t from_writer = 0;
  {
    std::lock_guard<std::mutex> lock(rejections_mutex_);
    auto [it, first] = rejections_.try_emplace(writer);
    WriterRejections& w = it->second;
    if (first) {
      std::ostringstream guid;
      guid << writer;
      w.topic = topic_;
      w.writer = guid.str();
      if (names_) w.participant = names_(writer.guidPrefix);
    }
    w.count += 1;
    w.by_kind[static_cast<int>(why)] += 1;
    w.last = why;
    from_writer = w.count;
    who = w.participant.empty() ? w.writer : w.writer + " ('" + w.participant + "')";
  }
  rejection_log_.warn(topic_ + ": dropped a malformed sample from writer " + who + ": " + describe(why) + " (" +
                      std::to_string(from_writer) + " from this writer, " + std::to_string(total) + " on the topic)");
}

std::vector<WriterRejections> ReaderListener::rejections() const {
  std::lock_guard<std::mutex> lock(rejections_mutex_);
  std::vector<WriterRejections> out;
  out.reserve(rejections_.size());
  for (const auto& [guid, w] : rejections_) out.push_back(w);
  return out;
}

void ReaderListener::on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                                  const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) {
  const auto total = static_cast<std::uint64_t>(status.total_count);
  if (events_ != nullptr && reader != nullptr) {
    const std::int64_t t = EventLog::now_ns();
    events_->record("requested_deadline_missed", topic_, t - to_ns(reader->get_qos().deadline().period), t,
                    static_cast<std::uint64_t>(std::max<std::int64_t>(1, status.total_count_change)));
  }
  deadline_missed_.store(total);
  deadline_log_.warn(topic_ + ": requested deadline missed (" + std::to_string(total) + " so far)");
  if (callbacks_.on_deadline_missed) callbacks_.on_deadline_missed(total);
}

void ReaderListener::on_sample_lost(eprosima::fastdds::dds::DataReader* /*reader*/,
                                    const eprosima::fastdds::dds::SampleLostStatus& status) {
  const auto total = static_cast<std::uint64_t>(status.total_count);
  samples_lost_.store(total);
  if (callbacks_.on_sample_lost) callbacks_.on_sample_lost(total);
}

void ReaderListener::on_subscription_matched(eprosima::fastdds::dds::DataReader* /*reader*/,
                                             const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) {
  matched_.store(info.current_count);
  if (callbacks_.on_writer_matched && info.current_count_change != 0) {
    eprosima::fastrtps::rtps::GUID_t guid;
    eprosima::fastrtps::rtps::iHandle2GUID(guid, info.last_publication_handle);
    callbacks_.on_writer_matched(guid, info.current_count_change > 0);
  }
}

void ReaderListener::on_data_available(eprosima::fastdds::dds::DataReader* /*reader*/) {
  if (callbacks_.on_data) callbacks_.on_data();
}

WriterListener::WriterListener(std::string topic, EventLog* events) : topic_(std::move(topic)), events_(events) {}

WriterStatus WriterListener::status() const {
  WriterStatus s;
  s.deadline_missed = deadline_missed_.load();
  s.deadline_early_reports = early_reports_.load();
  s.matched_readers = matched_.load();
  return s;
}

void WriterListener::on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter* writer,
                                                const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) {
  const std::int64_t now = EventLog::now_ns();
  const std::int64_t deadline = to_ns(writer->get_qos().deadline().period);
  const std::int64_t last = last_write_ns_.load();
  const auto n = static_cast<std::uint64_t>(std::max<std::int64_t>(1, status.total_count_change));
  // Fast DDS 2.9 arms this timer for the time left truncated to whole milliseconds
  // (DataWriterImpl::deadline_timer_reschedule), so it fires up to 1 ms before the deadline. A
  // report while the last write is younger than the deadline is that, not a miss: counted apart.
  if (last != 0 && now - last < deadline) {
    early_reports_.fetch_add(n);
    if (events_ != nullptr) events_->record("offered_deadline_early", topic_, last, now, n);
    return;
  }
  const std::uint64_t total = deadline_missed_.fetch_add(n) + n;
  if (events_ != nullptr) events_->record("offered_deadline_missed", topic_, now - deadline, now, n);
  deadline_log_.warn(topic_ + ": offered deadline missed (" + std::to_string(total) + " so far)");
}

void WriterListener::writing(eprosima::fastdds::dds::DataWriter* writer) {
  const std::int64_t now = EventLog::now_ns();
  const std::int64_t last = last_write_ns_.exchange(now);
  if (events_ == nullptr) return;
  std::int64_t deadline = deadline_ns_.load(std::memory_order_relaxed);
  if (deadline < 0) {
    const auto& period = writer->get_qos().deadline().period;
    deadline = period == eprosima::fastrtps::c_TimeInfinite ? std::numeric_limits<std::int64_t>::max() : to_ns(period);
    deadline_ns_.store(deadline, std::memory_order_relaxed);
  }
  if (last != 0 && now - last > deadline) events_->record("write_gap", topic_, last, now);
}

void WriterListener::on_publication_matched(eprosima::fastdds::dds::DataWriter* /*writer*/,
                                            const eprosima::fastdds::dds::PublicationMatchedStatus& info) {
  matched_.store(info.current_count);
}

}  // namespace hexapod::dds
