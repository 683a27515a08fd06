// Streaming parser for Dynamixel 1.0 packets (status packets on the host side, instruction
// packets in the emulator). Bytes go in as they arrive; complete, checked packets come out.
// Garbage before a header, bad lengths, bad checksums, unexpected IDs and unexpected parameter
// counts are dropped and counted; the parser resynchronises on the next FF FF, rescanning the
// bytes of a rejected candidate so that a good packet hidden inside it is not lost. No heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hexapod/protocol/dynamixel.hpp"

namespace hexapod::dynamixel {

struct Frame {
  std::uint8_t id = 0;
  std::uint8_t code = 0;  // error byte of a status packet, or the instruction
  std::uint8_t n_params = 0;
  std::array<std::uint8_t, 253> params{};
};

struct ParserStats {
  std::uint64_t frames = 0;           // accepted packets
  std::uint64_t garbage_bytes = 0;    // bytes skipped while looking for a header
  std::uint64_t checksum_errors = 0;
  std::uint64_t length_errors = 0;    // LEN out of range, or not the expected parameter count
  std::uint64_t wrong_id = 0;         // well-formed packet from an ID we did not ask
  std::uint64_t overflow_bytes = 0;   // bytes lost because push() got more than fits
  std::uint64_t dropped_packets() const { return checksum_errors + length_errors + wrong_id; }
};

class PacketParser {
 public:
  static constexpr int kAnyId = -1;
  static constexpr int kAnyLength = -1;
  static constexpr std::size_t kCapacity = 1024;

  // max_len bounds LEN (a status packet of the RX series has at most 2 + 50 params).
  explicit PacketParser(std::uint8_t max_len = 255) : max_len_(max_len) {}

  // Accept only packets from this ID with this many params (the reply we are waiting for).
  void expect(int id, int n_params) {
    expect_id_ = id;
    expect_params_ = n_params;
  }
  // Appends bytes; if they do not fit, the oldest buffered bytes are dropped and counted.
  void push(const std::uint8_t* data, std::size_t n);
  // Next complete packet, or false when more bytes are needed.
  bool next(Frame& out);
  // Forget buffered bytes (a new transaction starts); counters stay.
  void reset() { begin_ = end_ = 0; }
  std::size_t buffered() const { return end_ - begin_; }
  const ParserStats& stats() const { return stats_; }

 private:
  void drop(std::size_t n) { begin_ += n; }
  void compact();

  std::array<std::uint8_t, kCapacity> buf_{};
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  std::uint8_t max_len_;
  int expect_id_ = kAnyId;
  int expect_params_ = kAnyLength;
  ParserStats stats_;
};

}  // namespace hexapod::dynamixel
