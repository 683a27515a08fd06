#include "hexapod/service/command_writers.hpp"

#include "hexapod/supervisor/sensor_writers.hpp"

#include <cstdio>

namespace hexapod::service {

CommandWriters::Entry* CommandWriters::find(const Key& k) {
  for (auto& e : entries_)
    if (e.used && e.key == k) return &e;
  return nullptr;
}

CommandWriters::Entry* CommandWriters::slot(const Key& k) {
  if (Entry* e = find(k)) return e;
  for (auto& e : entries_)
    if (!e.used) {
      e = Entry{};
      e.key = k;
      e.used = true;
      return &e;
    }
  return nullptr;
}

void CommandWriters::matched(const Key& writer, std::string description) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry* e = slot(writer);
  if (e == nullptr) {
    ++overflow_;
    return;
  }
  e->matched = true;
  e->description = std::move(description);
}

void CommandWriters::unmatched(const Key& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (Entry* e = find(writer)) {
    e->used = false;
    e->matched = false;
  } else if (overflow_ > 0) {
    --overflow_;
  }
}

void CommandWriters::commanded(const Key& writer, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry* e = find(writer);
  if (e == nullptr) {  // its data came before the listener's match: matched all the same
    e = slot(writer);
    if (e == nullptr) return;
    e->matched = true;
  }
  e->last_command = now;
}

std::size_t CommandWriters::active(double now) const {
  std::size_t n = 0;
  for (const auto& e : entries_)
    if (e.used && e.matched && e.last_command >= 0.0 && now - e.last_command <= window_) ++n;
  return n + overflow_;
}

bool CommandWriters::update(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool c = active(now) >= 2;
  if (c == conflicted_) return false;
  conflicted_ = c;
  return true;
}

std::size_t CommandWriters::matched_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = overflow_;
  for (const auto& e : entries_) n += e.used && e.matched ? 1 : 0;
  return n;
}

std::string CommandWriters::describe(double now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string list;
  std::size_t n = 0;
  for (const auto& e : entries_) {
    if (!e.used || !e.matched) continue;
    ++n;
    std::string d = e.description.empty() ? supervisor::writer_key_hex(e.key) : e.description;
    if (!(e.last_command >= 0.0 && now - e.last_command <= window_)) d += " (matched, silent)";
    list += (list.empty() ? "" : ", ") + d;
  }
  if (overflow_ > 0) list += ", and " + std::to_string(overflow_) + " more";
  return std::to_string(n + overflow_) + " joint-command writers: " + list;
}

}  // namespace hexapod::service
