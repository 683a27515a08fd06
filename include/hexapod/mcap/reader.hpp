// An MCAP reader: a linear scan of the data section (chunks decompressed, their CRC and the data
// section CRC checked when written), delivering messages in file order, and the summary read
// through the footer for a quick look.
//
// A truncated file (a recorder killed, a copy of a file being written) is not an error: the scan
// stops at the first incomplete record and says so. A corrupt file is: a CRC mismatch, a record
// too short for its fields, a bad magic, or a record running past the end of a complete file
// throws Error with the byte offset; the reader is not to be used after one.
//
// One thread at a time. Memory: one chunk, compressed and uncompressed, whatever the file's size.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexapod/mcap/records.hpp"

namespace hexapod::mcap {

// Where the linear scan has got to.
struct ReadStatus {
  std::uint64_t messages = 0;  // complete messages delivered
  std::uint32_t chunks = 0;    // chunks read
  // The file ends before its footer and closing magic; `valid_bytes` is where the last complete
  // record ends (a repair tool would cut there and append a summary).
  bool truncated = false;
  std::uint64_t valid_bytes = 0;
  bool finished = false;  // no more messages: the footer was reached, or the file ended
  // From the summary section, as the scan passed it (files closed by their writer).
  std::optional<Statistics> statistics;
};

// The summary section, found through the footer.
struct Summary {
  Footer footer;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<SummaryOffset> summary_offsets;
};

class Reader {
 public:
  // Opens `path` and checks its magic. Throws Error when it cannot be read or is not MCAP.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The next message in file order; false once there is none (see status()). The message's data
  // stays valid until the next call.
  bool next(Message& out);
  // next() until the end; returns the final status.
  ReadStatus read_all(const std::function<void(const Message&)>& on_message);
  const ReadStatus& status() const;

  // As far as the scan has got: the Header record, and the Schema and Channel records seen.
  const Header& header() const;
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;

  // Whether the file ends with a Footer record and the magic (its writer closed it).
  bool complete() const;
  // The summary section through the footer (its CRC checked when written), independently of the
  // scan. nullopt when the file is not complete or has no summary.
  std::optional<Summary> read_summary();
  // The messages of the chunk that `index` points at (random access, as an indexed reader does),
  // in the chunk's order. Throws Error when no such chunk is at that offset.
  void read_chunk(const ChunkIndex& index, const std::function<void(const Message&)>& on_message);

  const std::string& path() const;

 private:
  struct Impl;
  Impl& live() const;  // throws Error on a moved-from reader
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::mcap
