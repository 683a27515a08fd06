#include "hexapod/supervisor/sensor_writers.hpp"

#include <cstdio>

namespace hexapod::supervisor {

SensorWriters::Entry* SensorWriters::find(const Key& k) {
  for (auto& e : entries_)
    if (e.used && e.key == k) return &e;
  return nullptr;
}

bool SensorWriters::sample(const Key& writer, double now) {
  Entry* e = find(writer);
  const bool fresh = e == nullptr;
  if (fresh) {  // a free slot, else the one seen longest ago (a writer long gone)
    e = &entries_[0];
    for (auto& c : entries_) {
      if (!c.used) {
        e = &c;
        break;
      }
      if (c.last < e->last) e = &c;
    }
    if (e == last_writer_) last_writer_ = nullptr;
    e->key = writer;
    e->used = true;
    e->last = -1.0;
    e->description.clear();
  } else if (e != last_writer_ && e->last >= 0.0 && now - e->last <= window_) {
    interleaved_ = true;  // another writer published since this one's last sample, and this one is still here
  }
  e->last = now;
  last_writer_ = e;
  return fresh;
}

void SensorWriters::name(const Key& writer, std::string description) {
  if (Entry* e = find(writer)) e->description = std::move(description);
}

std::size_t SensorWriters::alive(double now) const {
  std::size_t n = 0;
  for (const auto& e : entries_) n += e.used && e.last >= 0.0 && now - e.last <= window_ ? 1 : 0;
  return n;
}

bool SensorWriters::update(double now) {
  const bool was = conflicted_;
  if (!conflicted_ && interleaved_ && alive(now) >= 2) conflicted_ = true;
  else if (conflicted_ && alive(now) <= 1) conflicted_ = false;
  interleaved_ = false;
  return conflicted_ != was;
}

std::string writer_key_hex(const std::array<std::uint8_t, 16>& key) {
  char hex[33];
  for (std::size_t i = 0; i < key.size(); ++i) std::snprintf(hex + 2 * i, 3, "%02x", key[i]);
  return hex;
}

std::string SensorWriters::describe(double now) const {
  std::string list;
  std::size_t n = 0;
  for (const auto& e : entries_) {
    if (!(e.used && e.last >= 0.0 && now - e.last <= window_)) continue;
    ++n;
    list += (list.empty() ? "" : ", ") + (e.description.empty() ? writer_key_hex(e.key) : e.description);
  }
  return std::to_string(n) + " " + stream_ + " writers: " + list;
}

}  // namespace hexapod::supervisor
