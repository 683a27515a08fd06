// An MCAP writer for recorders: messages go into chunks (zstd or uncompressed), each closed chunk
// and its Message Index records reach the file with one write(2), so a recorder killed at any
// point leaves a file that hexapod::mcap::Reader reads up to its last complete chunk. close()
// adds the Data End record, the summary (Schema, Channel, Statistics, Chunk Index records and
// their Summary Offset records) and the Footer.
//
// Allocation: the chunk, its index and the output buffer are reused from chunk to chunk, so
// write() allocates nothing once they have grown (the summary grows by one Chunk Index a chunk).
// One thread at a time: a recorder with several subscriber threads serializes its write() calls.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "hexapod/mcap/records.hpp"

namespace hexapod::mcap {

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "hexapod-dds";
  Compression compression = Compression::zstd;
  int compression_level = 1;  // zstd level 1 (fast): a recorder shares its CPU with the robot
  // A chunk is closed once its uncompressed records reach this size.
  std::uint64_t chunk_size = 1024 * 1024;
  // ... or once it has been open this long (steady clock, checked in write()), so a slow topic
  // reaches the disk too; zero: size only. A recorder with a quiet period calls flush().
  std::chrono::milliseconds flush_interval{1000};
};

// What has been written so far.
struct WriterStats {
  std::uint64_t message_count = 0;     // all write() calls
  std::uint64_t messages_on_disk = 0;  // in closed chunks: what a reader finds after a SIGKILL
  std::uint32_t chunk_count = 0;       // closed chunks
  std::uint64_t bytes_written = 0;     // file size so far
};

class Writer {
 public:
  Writer();
  // open(path, options).
  explicit Writer(const std::string& path, const WriterOptions& options = {});
  // close(); an error there is lost: call close() to see it.
  ~Writer();
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Creates (or truncates) `path` and writes the magic and the Header record.
  void open(const std::string& path, const WriterOptions& options = {});
  bool is_open() const;

  // Returns the new schema's id (1, 2, ...). Schema and Channel records also go into the data
  // section (into the current chunk), before any message that uses them.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  // schema_id 0: no schema. Returns the new channel's id (1, 2, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  // One Message record; the chunk is closed (and written) when it is full or old enough.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::uint8_t* data, std::size_t size);
  // Closes the current chunk now (if it has records) and writes it.
  void flush();
  // Writes the last chunk, the data end, the summary, the footer and the closing magic, and
  // closes the file. A second call does nothing.
  void close();

  WriterStats stats() const;
  const std::string& path() const;

 private:
  struct Impl;
  Impl& live() const;  // throws Error on a moved-from writer
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::mcap
