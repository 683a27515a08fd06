#include "hexapod/service/rejections.hpp"

#include <algorithm>

#include "hexapod/dds/fastdds_log.hpp"

namespace hexapod::service {

nlohmann::json rejections_json(const std::vector<dds::WriterRejections>& rejections) {
  nlohmann::json by_topic = nlohmann::json::object();
  std::uint64_t total = 0;
  for (const auto& w : rejections) {
    nlohmann::json kinds = nlohmann::json::object();
    for (int k = 0; k < dds::kRejectionKinds; ++k)
      if (w.by_kind[k] > 0) kinds[dds::to_string(static_cast<dds::Rejection>(k))] = w.by_kind[k];
    auto& topic = by_topic[w.topic];
    if (topic.is_null()) topic = {{"total", 0}, {"writers", nlohmann::json::array()}};
    topic["total"] = topic["total"].get<std::uint64_t>() + w.count;
    topic["writers"].push_back({{"writer", w.writer}, {"participant", w.participant}, {"count", w.count},
                                {"by_kind", kinds}, {"last", dds::to_string(w.last)}});
    total += w.count;
  }
  // Too large for a bounded type's history slot: Fast DDS drops those before the type sees them.
  return {{"total", total}, {"by_topic", by_topic}, {"oversized_dropped_by_fastdds", dds::oversized_samples_dropped()}};
}

void RejectionReport::add_to(hw::DiagStatus& status, const std::vector<dds::WriterRejections>& rejections,
                             std::chrono::steady_clock::time_point now) {
  std::uint64_t total = 0;
  for (const auto& w : rejections) total += w.count;
  status.values.emplace_back("samples_rejected", std::to_string(total));
  if (total == 0) return;
  if (total > last_total_) {
    last_total_ = total;
    last_growth_ = now;
  }
  // The writer whose last rejection came latest is not tracked; the one with the most is named.
  const auto worst = std::max_element(rejections.begin(), rejections.end(),
                                      [](const auto& a, const auto& b) { return a.count < b.count; });
  std::string who = worst->writer + (worst->participant.empty() ? "" : " ('" + worst->participant + "')");
  status.values.emplace_back("rejected_from", worst->topic + " from " + who + ": " + dds::describe(worst->last));
  if (now - last_growth_ <= recent_) {
    status.level = std::max(status.level, hw::DiagLevel::kWarn);
    status.message += "; dropping malformed samples (" + std::to_string(total) + " so far)";
  }
}

}  // namespace hexapod::service
