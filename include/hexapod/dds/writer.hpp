// Typed DataWriter handle. Owned by the Context that made it: valid while the Context lives.
#pragma once

#include <chrono>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "hexapod/dds/listeners.hpp"

namespace hexapod::dds {

template <class T>
class Writer {
 public:
  Writer(eprosima::fastdds::dds::DataWriter* writer, WriterListener* listener)
      : writer_(writer), listener_(listener) {}

  // Publishes one sample. False if Fast DDS refused it (no exception: callable from a loop).
  bool write(const T& sample) {
    // DataWriter::write takes void*; it does not modify the sample.
    listener_->writing(writer_);  // before: a report while this write runs is not a miss
    return writer_->write(const_cast<T*>(&sample));
  }

  WriterStatus status() const { return listener_->status(); }

  // Polls until at least n readers are matched or the timeout passes. For start-up and tests.
  bool wait_for_readers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (listener_->status().matched_readers < n) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

  eprosima::fastdds::dds::DataWriter* entity() const { return writer_; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
  WriterListener* listener_;
};

}  // namespace hexapod::dds
