// Typed DataReader handle. Owned by the Context that made it: valid while the Context lives.
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "hexapod/dds/checked_type.hpp"
#include "hexapod/dds/listeners.hpp"

namespace hexapod::dds {

template <class T>
struct Sample {
  T data;
  eprosima::fastdds::dds::SampleInfo info;
};

// The writer-side sequence number of a sample (what JointCommand.state_seq echoes).
inline std::uint64_t sequence_number(const eprosima::fastdds::dds::SampleInfo& info) {
  return info.sample_identity.sequence_number().to64long();
}

template <class T>
class Reader {
 public:
  Reader(eprosima::fastdds::dds::DataReader* reader, ReaderListener* listener)
      : reader_(reader), listener_(listener) {}

  // Takes every pending sample and leaves the newest valid one in `out` (and its info in *info;
  // how many valid samples were taken in *taken). False when there was none; `out` is then
  // unchanged. A malformed sample is dropped and counted (status().samples_rejected): `out` keeps
  // the last good one. Samples are read into a scratch that swaps with `out`, so once both have
  // grown to the samples' size a take costs no allocation.
  bool take_latest(T& out, eprosima::fastdds::dds::SampleInfo* info = nullptr, std::size_t* taken = nullptr) {
    return take_latest(out, info, taken, [](const eprosima::fastdds::dds::SampleInfo&) {});
  }
  // As above; each(info) is called for every valid sample taken (e.g. to see who wrote it).
  template <class Each>
  bool take_latest(T& out, eprosima::fastdds::dds::SampleInfo* info, std::size_t* taken, Each&& each) {
    eprosima::fastdds::dds::SampleInfo current;
    std::size_t n = 0;
    for (Take t; (t = take_one(scratch_, current, [](const eprosima::fastrtps::rtps::SampleIdentity&) {})) != Take::kNone;) {
      if (t != Take::kValid) continue;
      ++n;
      each(current);
      if (info != nullptr) *info = current;
      std::swap(out, scratch_);
    }
    if (taken != nullptr) *taken = n;
    return n > 0;
  }

  // Takes every pending valid sample, appended to out in arrival order. Returns how many.
  // rejected(id) is called with the writer and sequence number of each malformed sample dropped,
  // in arrival order with the valid ones (e.g. to keep a sequence count).
  template <class Rejected>
  std::size_t take_all(std::vector<Sample<T>>& out, Rejected&& rejected) {
    std::size_t n = 0;
    Sample<T> sample;
    for (Take t; (t = take_one(sample.data, sample.info, rejected)) != Take::kNone;) {
      if (t != Take::kValid) continue;
      out.push_back(sample);
      ++n;
    }
    return n;
  }
  std::size_t take_all(std::vector<Sample<T>>& out) {
    return take_all(out, [](const eprosima::fastrtps::rtps::SampleIdentity&) {});
  }

  // Takes every pending valid sample and calls each(sample) on it, in arrival order (on a topic
  // with several writers, e.g. /diagnostics, none is lost to a newer one). Returns how many.
  template <class Each>
  std::size_t take_each(Each&& each) {
    eprosima::fastdds::dds::SampleInfo info;
    std::size_t n = 0;
    for (Take t; (t = take_one(scratch_, info, [](const eprosima::fastrtps::rtps::SampleIdentity&) {})) != Take::kNone;) {
      if (t != Take::kValid) continue;
      ++n;
      each(static_cast<const T&>(scratch_));
    }
    return n;
  }

  ReaderStatus status() const { return listener_->status(); }

  // Polls until at least n writers are matched or the timeout passes. For start-up and tests.
  bool wait_for_writers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (listener_->status().matched_writers < n) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  std::vector<WriterRejections> rejections() const { return listener_->rejections(); }

  eprosima::fastdds::dds::DataReader* entity() const { return reader_; }

 private:
  enum class Take { kNone, kValid, kInvalid, kRejected };
  // One sample: kInvalid for a dispose (no data), kRejected for a malformed one. Fast DDS skips
  // a sample whose deserialize() fails and takes the next: those are counted here, from the
  // TakeScope, and passed to rejected() before the sample that follows them.
  template <class Rejected>
  Take take_one(T& into, eprosima::fastdds::dds::SampleInfo& info, Rejected&& rejected) {
    TakeScope scope;
    const bool ok = reader_->take_next_sample(&into, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    bool returned_refused = false;
    for (const RefusedSample& r : scope.refused()) {
      listener_->rejected(r.id.writer_guid(), r.why);
      rejected(r.id);
      returned_refused = returned_refused || (ok && info.sample_identity == r.id);
    }
    if (!ok) return scope.refused().empty() ? Take::kNone : Take::kRejected;
    if (!info.valid_data) return Take::kInvalid;  // Fast DDS deserialises only valid samples
    // A Fast DDS that hands a refused sample over after all: dropped here.
    return returned_refused ? Take::kRejected : Take::kValid;
  }

  eprosima::fastdds::dds::DataReader* reader_;
  ReaderListener* listener_;
  T scratch_;
};

}  // namespace hexapod::dds
