// MCAP serialization (spec "Serialization"): little-endian integers, uint32-length-prefixed
// strings, byte arrays and maps. Private to the writer and the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexapod/mcap/records.hpp"

namespace hexapod::mcap::wire {

// opcode (1) + record content length (8).
inline constexpr std::size_t kRecordPrefix = 9;

inline std::uint64_t load_le(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}

inline void store_le(std::uint8_t* p, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Appends fields to a byte buffer (which keeps its capacity between uses).
class Out {
 public:
  explicit Out(std::vector<std::uint8_t>& buffer) : b_(buffer) {}

  void u8(std::uint8_t v) { b_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(const void* data, std::size_t size) {
    if (size == 0) return;
    const std::size_t at = b_.size();
    b_.resize(at + size);
    std::memcpy(b_.data() + at, data, size);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void map(const std::map<std::string, std::string>& m) {
    const std::size_t at = length32();
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
    end_length32(at);
  }
  // A uint32 byte length to patch once its array or map is written.
  std::size_t length32() {
    const std::size_t at = b_.size();
    u32(0);
    return at;
  }
  void end_length32(std::size_t at) { store_le(b_.data() + at, b_.size() - at - 4, 4); }
  // A record: opcode and a length to patch by end_record(), which returns the record's size.
  std::size_t begin_record(Opcode op) {
    const std::size_t at = b_.size();
    u8(static_cast<std::uint8_t>(op));
    u64(0);
    return at;
  }
  std::size_t end_record(std::size_t at) {
    store_le(b_.data() + at + 1, b_.size() - at - kRecordPrefix, 8);
    return b_.size() - at;
  }
  std::size_t size() const { return b_.size(); }

 private:
  void le(std::uint64_t v, std::size_t n) {
    const std::size_t at = b_.size();
    b_.resize(at + n);
    store_le(b_.data() + at, v, n);
  }
  std::vector<std::uint8_t>& b_;
};

// A field that does not fit in its record; the reader adds the file and the offset.
class Malformed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads fields of one record's content, each checked against the content's end.
class In {
 public:
  In(const std::uint8_t* data, std::uint64_t size) : p_(data), end_(data + size) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(load_le(take(1), 1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(load_le(take(2), 2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(load_le(take(4), 4)); }
  std::uint64_t u64() { return load_le(take(8), 8); }
  std::string str() {
    const std::uint32_t n = u32();
    const auto* p = take(n);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  std::map<std::string, std::string> string_map() {
    In m = sub(u32());
    std::map<std::string, std::string> out;
    while (m.remaining() > 0) {
      std::string k = m.str();
      out[std::move(k)] = m.str();
    }
    return out;
  }
  std::map<std::uint16_t, std::uint64_t> u16_u64_map() {
    In m = sub(u32());
    std::map<std::uint16_t, std::uint64_t> out;
    while (m.remaining() > 0) {
      const std::uint16_t k = m.u16();
      out[k] = m.u64();
    }
    return out;
  }
  // The next `n` bytes as a reader of their own.
  In sub(std::uint64_t n) {
    const auto* p = take(n);
    return In(p, n);
  }
  const std::uint8_t* take(std::uint64_t n) {
    if (n > remaining()) throw Malformed("a field runs past the end of the record");
    const auto* p = p_;
    p_ += n;
    return p;
  }
  const std::uint8_t* position() const { return p_; }
  std::uint64_t remaining() const { return static_cast<std::uint64_t>(end_ - p_); }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace hexapod::mcap::wire
