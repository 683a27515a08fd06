#include "hexapod/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "crc32.hpp"
#include "wire.hpp"

namespace hexapod::mcap {
namespace {

using Clock = std::chrono::steady_clock;

// Message record content before `data`: channel_id, sequence, log_time, publish_time.
constexpr std::size_t kMessageFields = 2 + 4 + 8 + 8;

struct ChannelState {
  std::uint64_t message_count = 0;
  // Message Index entries of the open chunk: log_time, offset in the uncompressed records.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> index;
};

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  int fd = -1;
  bool failed = false;  // a write failed: the file is abandoned, close() only releases it
  std::uint64_t offset = 0;
  std::uint32_t data_crc = 0;  // of every byte written so far, for the Data End record
  ZSTD_CCtx* cctx = nullptr;

  // The open chunk: its uncompressed records, time range, and the channels with messages in it
  // (in the order of their first message: the order of the Message Index records).
  std::vector<std::uint8_t> chunk;
  std::uint64_t chunk_start_time = 0;
  std::uint64_t chunk_end_time = 0;
  std::uint64_t chunk_messages = 0;
  Clock::time_point chunk_opened;
  std::vector<std::uint16_t> chunk_channels;

  std::vector<std::uint8_t> out;  // the bytes of the next write(2)
  std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;

  // The summary's groups, kept as serialized records.
  std::vector<std::uint8_t> schema_records;
  std::vector<std::uint8_t> channel_records;
  std::vector<std::uint8_t> chunk_index_records;
  std::uint16_t schema_count = 0;
  std::vector<ChannelState> channels;  // [id - 1]

  WriterStats stats;
  std::uint64_t message_start_time = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t message_end_time = 0;

  ~Impl() { release(); }

  void release() {
    if (cctx != nullptr) ZSTD_freeCCtx(cctx);
    cctx = nullptr;
    if (fd >= 0) ::close(fd);
    fd = -1;
  }

  [[noreturn]] void fail(const std::string& what) const { throw Error("hexapod::mcap::Writer: " + path + ": " + what); }

  void check_usable(const char* call) const {
    if (fd < 0) fail(std::string(call) + ": the writer is not open");
    if (failed) fail(std::string(call) + ": an earlier write failed; the file is abandoned");
  }

  const char* compression_name() const { return options.compression == Compression::zstd ? "zstd" : ""; }

  // Sends `out` with write(2): once this returns, a SIGKILL of the process loses none of it.
  void write_out(bool data_section) {
    if (data_section) data_crc = crc32(data_crc, out.data(), out.size());
    const std::uint8_t* p = out.data();
    std::size_t left = out.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        failed = true;
        fail("write failed at offset " + std::to_string(offset) + ": " + std::strerror(n < 0 ? errno : EIO));
      }
      p += n;
      left -= static_cast<std::size_t>(n);
      offset += static_cast<std::uint64_t>(n);
    }
    out.clear();
  }

  void note_chunk_record() {
    if (chunk.empty() && options.flush_interval.count() > 0) chunk_opened = Clock::now();
  }

  void open(const std::string& file, const WriterOptions& opts) {
    if (fd >= 0) fail("open(" + file + "): the writer is already open; close() it first");
    path = file;
    options = opts;
    if (options.chunk_size == 0) options.chunk_size = 1;
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(std::string("cannot open for writing: ") + std::strerror(errno));
    if (options.compression == Compression::zstd) {
      cctx = ZSTD_createCCtx();
      if (cctx == nullptr) fail("cannot create a zstd compression context");
    }
    wire::Out o(out);
    o.raw(kMagic.data(), kMagic.size());
    const std::size_t r = o.begin_record(Opcode::Header);
    o.str(options.profile);
    o.str(options.library);
    o.end_record(r);
    write_out(true);
    stats.bytes_written = offset;
  }

  // A Schema or Channel record: into the summary's group, and a copy into the open chunk.
  void add_definition(std::vector<std::uint8_t>& group, std::size_t record_at) {
    note_chunk_record();
    chunk.insert(chunk.end(), group.begin() + static_cast<std::ptrdiff_t>(record_at), group.end());
  }

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
    check_usable("add_schema");
    if (schema_count == std::numeric_limits<std::uint16_t>::max()) fail("add_schema: too many schemas");
    const auto id = static_cast<std::uint16_t>(schema_count + 1);
    wire::Out o(schema_records);
    const std::size_t at = o.begin_record(Opcode::Schema);
    o.u16(id);
    o.str(name);
    o.str(encoding);
    o.str(data);  // uint32 length-prefixed bytes
    o.end_record(at);
    add_definition(schema_records, at);
    schema_count = id;
    return id;
  }

  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& encoding,
                            const std::map<std::string, std::string>& metadata) {
    check_usable("add_channel");
    if (schema_id > schema_count) fail("add_channel(" + topic + "): unknown schema id " + std::to_string(schema_id));
    if (channels.size() >= std::numeric_limits<std::uint16_t>::max()) fail("add_channel: too many channels");
    const auto id = static_cast<std::uint16_t>(channels.size() + 1);
    wire::Out o(channel_records);
    const std::size_t at = o.begin_record(Opcode::Channel);
    o.u16(id);
    o.u16(schema_id);
    o.str(topic);
    o.str(encoding);
    o.map(metadata);
    o.end_record(at);
    add_definition(channel_records, at);
    channels.emplace_back();
    return id;
  }

  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
             const std::uint8_t* data, std::size_t size) {
    check_usable("write");
    if (channel_id == 0 || channel_id > channels.size())
      fail("write: unknown channel id " + std::to_string(channel_id));
    if (data == nullptr && size > 0) fail("write: null data with size " + std::to_string(size));
    note_chunk_record();
    const std::size_t at = chunk.size();
    chunk.resize(at + wire::kRecordPrefix + kMessageFields + size);
    std::uint8_t* p = chunk.data() + at;
    p[0] = static_cast<std::uint8_t>(Opcode::Message);
    wire::store_le(p + 1, kMessageFields + size, 8);
    wire::store_le(p + 9, channel_id, 2);
    wire::store_le(p + 11, sequence, 4);
    wire::store_le(p + 15, log_time, 8);
    wire::store_le(p + 23, publish_time, 8);
    if (size > 0) std::memcpy(p + 31, data, size);

    ChannelState& ch = channels[channel_id - 1];
    if (ch.index.empty()) chunk_channels.push_back(channel_id);
    ch.index.emplace_back(log_time, at);
    ++ch.message_count;
    chunk_start_time = chunk_messages == 0 ? log_time : std::min(chunk_start_time, log_time);
    chunk_end_time = chunk_messages == 0 ? log_time : std::max(chunk_end_time, log_time);
    ++chunk_messages;
    ++stats.message_count;
    message_start_time = std::min(message_start_time, log_time);
    message_end_time = std::max(message_end_time, log_time);

    if (chunk.size() >= options.chunk_size ||
        (options.flush_interval.count() > 0 && Clock::now() - chunk_opened >= options.flush_interval))
      close_chunk();
  }

  // The Chunk record and its Message Index records, in one write(2); its Chunk Index for later.
  void close_chunk() {
    if (chunk.empty()) return;
    const std::uint64_t chunk_start = offset;
    const std::uint32_t records_crc = crc32(0, chunk.data(), chunk.size());
    wire::Out o(out);
    const std::size_t record = o.begin_record(Opcode::Chunk);
    o.u64(chunk_start_time);
    o.u64(chunk_end_time);
    o.u64(chunk.size());  // uncompressed_size
    o.u32(records_crc);   // uncompressed_crc
    o.str(compression_name());
    const std::size_t records_length_at = o.size();
    o.u64(0);
    const std::size_t records_at = o.size();
    if (options.compression == Compression::zstd) {
      const std::size_t bound = ZSTD_compressBound(chunk.size());
      out.resize(records_at + bound);
      const std::size_t n = ZSTD_compressCCtx(cctx, out.data() + records_at, bound, chunk.data(), chunk.size(),
                                              options.compression_level);
      if (ZSTD_isError(n) != 0u) {
        failed = true;
        fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      }
      out.resize(records_at + n);
    } else {
      o.raw(chunk.data(), chunk.size());
    }
    const std::uint64_t compressed_size = out.size() - records_at;
    wire::store_le(out.data() + records_length_at, compressed_size, 8);
    const std::uint64_t chunk_length = o.end_record(record);

    index_offsets.clear();
    for (const std::uint16_t id : chunk_channels) {
      index_offsets.emplace_back(id, chunk_start + out.size());
      const auto& entries = channels[id - 1].index;
      const std::size_t r = o.begin_record(Opcode::MessageIndex);
      o.u16(id);
      o.u32(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [log_time, at] : entries) {
        o.u64(log_time);
        o.u64(at);
      }
      o.end_record(r);
    }
    const std::uint64_t message_index_length = out.size() - chunk_length;
    write_out(true);

    wire::Out ci(chunk_index_records);
    const std::size_t r = ci.begin_record(Opcode::ChunkIndex);
    ci.u64(chunk_start_time);
    ci.u64(chunk_end_time);
    ci.u64(chunk_start);
    ci.u64(chunk_length);
    const std::size_t map_at = ci.length32();
    for (const auto& [id, at] : index_offsets) {
      ci.u16(id);
      ci.u64(at);
    }
    ci.end_length32(map_at);
    ci.u64(message_index_length);
    ci.str(compression_name());
    ci.u64(compressed_size);
    ci.u64(chunk.size());
    ci.end_record(r);

    ++stats.chunk_count;
    stats.messages_on_disk += chunk_messages;
    stats.bytes_written = offset;
    for (const std::uint16_t id : chunk_channels) channels[id - 1].index.clear();
    chunk_channels.clear();
    chunk.clear();
    chunk_messages = 0;
    chunk_start_time = chunk_end_time = 0;
  }

  void close() {
    if (fd < 0) return;
    if (failed) {
      release();
      return;
    }
    close_chunk();
    wire::Out o(out);
    std::size_t r = o.begin_record(Opcode::DataEnd);
    o.u32(data_crc);
    o.end_record(r);

    const std::uint64_t summary_start = offset + out.size();
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, const std::vector<std::uint8_t>& records) {
      if (records.empty()) return;
      groups.push_back({static_cast<std::uint8_t>(op), offset + out.size(), records.size()});
      o.raw(records.data(), records.size());
    };
    group(Opcode::Schema, schema_records);
    group(Opcode::Channel, channel_records);
    // Statistics after the Channel records, as the spec requires when it has channel counts.
    const std::uint64_t statistics_at = offset + out.size();
    r = o.begin_record(Opcode::Statistics);
    o.u64(stats.message_count);
    o.u16(schema_count);
    o.u32(static_cast<std::uint32_t>(channels.size()));
    o.u32(0);  // attachment_count
    o.u32(0);  // metadata_count
    o.u32(stats.chunk_count);
    o.u64(stats.message_count > 0 ? message_start_time : 0);
    o.u64(message_end_time);
    const std::size_t map_at = o.length32();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      o.u16(static_cast<std::uint16_t>(i + 1));
      o.u64(channels[i].message_count);
    }
    o.end_length32(map_at);
    groups.push_back({static_cast<std::uint8_t>(Opcode::Statistics), statistics_at, o.end_record(r)});
    group(Opcode::ChunkIndex, chunk_index_records);

    const std::uint64_t summary_offset_start = offset + out.size();
    for (const SummaryOffset& g : groups) {
      r = o.begin_record(Opcode::SummaryOffset);
      o.u8(g.group_opcode);
      o.u64(g.group_start);
      o.u64(g.group_length);
      o.end_record(r);
    }
    // The Footer's length written now, not patched: summary_crc covers it.
    o.u8(static_cast<std::uint8_t>(Opcode::Footer));
    o.u64(8 + 8 + 4);
    o.u64(summary_start);
    o.u64(summary_offset_start);
    // summary_crc: from the summary's first record through summary_offset_start above.
    const std::size_t summary_at = summary_start - offset;
    o.u32(crc32(0, out.data() + summary_at, out.size() - summary_at));
    o.raw(kMagic.data(), kMagic.size());
    write_out(false);
    stats.bytes_written = offset;

    const int closing = fd;
    fd = -1;
    release();
    if (::close(closing) != 0) fail(std::string("close failed: ") + std::strerror(errno));
  }
};

Writer::Writer() : impl_(std::make_unique<Impl>()) {}

Writer::Writer(const std::string& path, const WriterOptions& options) : Writer() { open(path, options); }

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw; close() reports
  }
}

Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {  // NOLINT(bugprone-empty-catch): as in the destructor
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

Writer::Impl& Writer::live() const {
  if (!impl_) throw Error("hexapod::mcap::Writer: used after it was moved from");
  return *impl_;
}

void Writer::open(const std::string& path, const WriterOptions& options) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  if (impl_->fd < 0) impl_ = std::make_unique<Impl>();  // a fresh state for each file
  impl_->open(path, options);
}

bool Writer::is_open() const { return impl_ && impl_->fd >= 0; }

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  return live().add_schema(name, encoding, data);
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  return live().add_channel(schema_id, topic, message_encoding, metadata);
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  live().write(channel_id, sequence, log_time_ns, publish_time_ns, data, size);
}

void Writer::flush() {
  Impl& w = live();
  w.check_usable("flush");
  w.close_chunk();
}

void Writer::close() {
  if (impl_) impl_->close();
}

WriterStats Writer::stats() const { return impl_ ? impl_->stats : WriterStats{}; }

const std::string& Writer::path() const { return live().path; }

}  // namespace hexapod::mcap
