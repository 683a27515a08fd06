#include "hexapod/dds/event_log.hpp"

#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hexapod::dds {

EventLog::EventLog(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (file_ == nullptr) throw std::runtime_error("cannot write the event log " + path + ": " + std::strerror(errno));
}

EventLog::~EventLog() {
  std::fprintf(file_, "{\"event\":\"end\",\"t_ns\":%lld}\n", static_cast<long long>(now_ns()));
  std::fclose(file_);
}

std::int64_t EventLog::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void EventLog::start(std::string_view service, double period_ms, std::string_view cpus_json, std::string_view sched) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(file_, "{\"event\":\"start\",\"service\":\"%.*s\",\"pid\":%d,\"t_ns\":%lld,\"period_ms\":%.6g,\"cpus\":%.*s,"
               "\"sched\":\"%.*s\"}\n",
               static_cast<int>(service.size()), service.data(), static_cast<int>(::getpid()),
               static_cast<long long>(now_ns()), period_ms, static_cast<int>(cpus_json.size()), cpus_json.data(),
               static_cast<int>(sched.size()), sched.data());
  std::fflush(file_);
}

void EventLog::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(file_, "{\"event\":\"stop\",\"t_ns\":%lld}\n", static_cast<long long>(now_ns()));
  std::fflush(file_);
}

void EventLog::record(std::string_view event, std::string_view topic, std::int64_t from_ns, std::int64_t to_ns,
                      std::uint64_t count) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Topic names are DDS names (letters, digits, '/', '_'): nothing to escape.
  std::fprintf(file_, "{\"event\":\"%.*s\",\"topic\":\"%.*s\",\"from_ns\":%lld,\"to_ns\":%lld,\"count\":%llu}\n",
               static_cast<int>(event.size()), event.data(), static_cast<int>(topic.size()), topic.data(),
               static_cast<long long>(from_ns), static_cast<long long>(to_ns), static_cast<unsigned long long>(count));
  std::fflush(file_);
}

}  // namespace hexapod::dds
