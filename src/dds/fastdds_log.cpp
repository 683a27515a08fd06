#include "hexapod/dds/fastdds_log.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

namespace hexapod::dds {
namespace {

std::atomic<std::uint64_t> g_oversized{0};
// Set at exit, before spdlog's statics go: Fast DDS's logging thread can outlive them (a process
// that ends 20 ms after a rejected profile file crashed in spdlog's freed sink, 1 run in 3).
std::atomic<bool> g_exiting{false};

class RateLimitedConsumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& e) override {
    using Kind = eprosima::fastdds::dds::Log::Kind;
    if (e.message.find("larger than the history payload size") != std::string::npos) g_oversized.fetch_add(1);
    const std::string category = e.context.category != nullptr ? e.context.category : "";
    // Messages carry numbers (sizes, GUIDs): their first 40 characters tell one kind from another.
    const std::string key = category + "|" + e.message.substr(0, 40);
    const auto now = std::chrono::steady_clock::now();
    std::uint64_t held = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& s = seen_[key];
      if (s.logged && now - s.last < std::chrono::seconds(1)) {
        ++s.held;
        return;
      }
      held = s.held;
      s = {true, now, 0};
      if (seen_.size() > 256) seen_.clear();  // bounded whatever the messages
    }
    const std::string text = "Fast DDS " + category + ": " + e.message +
                             (held > 0 ? " (" + std::to_string(held) + " similar held back)" : "");
    if (g_exiting.load()) {  // spdlog may be gone: plain stderr
      std::fprintf(stderr, "%s\n", text.c_str());
      return;
    }
    if (e.kind == Kind::Error)
      spdlog::error("{}", text);
    else if (e.kind == Kind::Warning)
      spdlog::warn("{}", text);
    else
      spdlog::info("{}", text);
  }

 private:
  struct Seen {
    bool logged = false;
    std::chrono::steady_clock::time_point last{};
    std::uint64_t held = 0;
  };
  std::mutex mutex_;
  std::map<std::string, Seen> seen_;
};

}  // namespace

void install_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastdds::dds::Log::ClearConsumers();
    eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<RateLimitedConsumer>());
    // spdlog's registry exists before this handler is registered, so the handler runs before the
    // registry's destructor: Fast DDS's log thread is drained and stopped while spdlog still works.
    spdlog::default_logger();
    std::atexit([] {
      eprosima::fastdds::dds::Log::Flush();
      g_exiting = true;
      eprosima::fastdds::dds::Log::KillThread();
    });
  });
}

std::uint64_t oversized_samples_dropped() { return g_oversized.load(); }

}  // namespace hexapod::dds
