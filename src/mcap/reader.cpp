#include "hexapod/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "crc32.hpp"
#include "wire.hpp"

namespace hexapod::mcap {

std::string opcode_name(std::uint8_t opcode) {
  static const char* const kNames[] = {"",           "Header",        "Footer",          "Schema",
                                       "Channel",    "Message",       "Chunk",           "MessageIndex",
                                       "ChunkIndex", "Attachment",    "AttachmentIndex", "Statistics",
                                       "Metadata",   "MetadataIndex", "SummaryOffset",   "DataEnd"};
  if (opcode >= 1 && opcode <= 0x0F) return kNames[opcode];
  char buf[16];
  std::snprintf(buf, sizeof buf, "opcode 0x%02X", opcode);
  return buf;
}

namespace {

// Footer record (opcode, length, summary_start, summary_offset_start, summary_crc) and magic.
constexpr std::uint64_t kFooterRecord = wire::kRecordPrefix + 8 + 8 + 4;
constexpr std::uint64_t kMessageFields = 2 + 4 + 8 + 8;
// An uncompressed_size beyond this is a corrupt field, not a chunk to allocate.
constexpr std::uint64_t kMaxChunkSize = std::uint64_t{1} << 32;
constexpr std::size_t kSkipPiece = 1 << 20;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

Schema parse_schema(wire::In in) {
  Schema s;
  s.id = in.u16();
  s.name = in.str();
  s.encoding = in.str();
  const std::uint32_t n = in.u32();
  const std::uint8_t* p = in.take(n);
  s.data.assign(p, p + n);
  return s;
}

Channel parse_channel(wire::In in) {
  Channel c;
  c.id = in.u16();
  c.schema_id = in.u16();
  c.topic = in.str();
  c.message_encoding = in.str();
  c.metadata = in.string_map();
  return c;
}

Statistics parse_statistics(wire::In in) {
  Statistics s;
  s.message_count = in.u64();
  s.schema_count = in.u16();
  s.channel_count = in.u32();
  s.attachment_count = in.u32();
  s.metadata_count = in.u32();
  s.chunk_count = in.u32();
  s.message_start_time = in.u64();
  s.message_end_time = in.u64();
  s.channel_message_counts = in.u16_u64_map();
  return s;
}

ChunkIndex parse_chunk_index(wire::In in) {
  ChunkIndex c;
  c.message_start_time = in.u64();
  c.message_end_time = in.u64();
  c.chunk_start_offset = in.u64();
  c.chunk_length = in.u64();
  c.message_index_offsets = in.u16_u64_map();
  c.message_index_length = in.u64();
  c.compression = in.str();
  c.compressed_size = in.u64();
  c.uncompressed_size = in.u64();
  return c;
}

SummaryOffset parse_summary_offset(wire::In in) {
  SummaryOffset s;
  s.group_opcode = in.u8();
  s.group_start = in.u64();
  s.group_length = in.u64();
  return s;
}

Footer parse_footer(wire::In in) {
  Footer f;
  f.summary_start = in.u64();
  f.summary_offset_start = in.u64();
  f.summary_crc = in.u32();
  return f;
}

void parse_message(const std::uint8_t* p, std::uint64_t size, Message& m) {
  if (size < kMessageFields)
    throw wire::Malformed("a Message record has at least " + std::to_string(kMessageFields) + " bytes, this one " +
                          std::to_string(size));
  wire::In in(p, size);
  m.channel_id = in.u16();
  m.sequence = in.u32();
  m.log_time = in.u64();
  m.publish_time = in.u64();
  m.data = in.position();
  m.size = static_cast<std::size_t>(in.remaining());
}

struct RecordHead {
  std::uint8_t opcode = 0;
  std::uint64_t length = 0;  // of the content
  std::uint64_t offset = 0;  // of the opcode in the file
};

// The records of one decoded chunk.
struct ChunkRecords {
  const std::uint8_t* data = nullptr;
  std::uint64_t size = 0;
  std::uint64_t pos = 0;
  std::uint64_t chunk_offset = 0;  // of the Chunk record in the file, for messages
};

}  // namespace

struct Reader::Impl {
  std::string path;
  int fd = -1;
  std::uint64_t size = 0;
  bool complete = false;
  enum class Phase { data, summary, done } phase = Phase::data;
  std::uint64_t pos = 0;       // offset of the next top-level record
  std::uint32_t data_crc = 0;  // of the bytes before `pos`, while in the data section
  ZSTD_DCtx* dctx = nullptr;

  std::vector<std::uint8_t> content;       // the current top-level record's content
  std::vector<std::uint8_t> decompressed;  // the current chunk's records
  std::vector<std::uint8_t> skip_buffer;
  ChunkRecords chunk;
  bool in_chunk = false;

  Header header;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  ReadStatus status;

  ~Impl() {
    if (dctx != nullptr) ZSTD_freeDCtx(dctx);
    if (fd >= 0) ::close(fd);
  }

  [[noreturn]] void fail(const std::string& what) const { throw Error("hexapod::mcap::Reader: " + path + ": " + what); }

  static std::string at(std::uint64_t offset) { return "offset " + std::to_string(offset); }

  void read_at(std::uint64_t offset, void* dst, std::size_t n) const {
    auto* p = static_cast<std::uint8_t*>(dst);
    while (n > 0) {
      const ssize_t got = ::pread(fd, p, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) fail("read failed at " + at(offset) + ": " + std::strerror(errno));
      if (got == 0) fail("the file ended at " + at(offset) + " while being read (did it shrink?)");
      p += got;
      n -= static_cast<std::size_t>(got);
      offset += static_cast<std::uint64_t>(got);
    }
  }

  void open(const std::string& file) {
    path = file;
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(std::string("cannot stat: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail("not a regular file");
    size = static_cast<std::uint64_t>(st.st_size);
    dctx = ZSTD_createDCtx();
    if (dctx == nullptr) fail("cannot create a zstd decompression context");

    std::uint8_t magic[kMagic.size()] = {};
    const std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(size, kMagic.size()));
    read_at(0, magic, have);
    if (!std::equal(magic, magic + have, kMagic.begin())) fail("not an MCAP file (bad magic at offset 0)");
    if (have < kMagic.size()) {  // a prefix of the magic: a file cut before its first record
      end(true);
      return;
    }
    data_crc = crc32(0, magic, have);
    pos = kMagic.size();
    status.valid_bytes = pos;
    complete = has_footer();

    RecordHead h;
    if (!read_head(h)) return;
    if (h.opcode != static_cast<std::uint8_t>(Opcode::Header))
      fail("not an MCAP file: the record at " + at(h.offset) + " is " + opcode_name(h.opcode) + ", not a Header");
    read_content(h);
    guarded(h, [&] {
      wire::In in(content.data(), content.size());
      header.profile = in.str();
      header.library = in.str();
    });
  }

  bool has_footer() const {
    if (size < kMagic.size() * 2 + kFooterRecord) return false;
    std::uint8_t tail[kFooterRecord + kMagic.size()];
    read_at(size - sizeof tail, tail, sizeof tail);
    return tail[0] == static_cast<std::uint8_t>(Opcode::Footer) && wire::load_le(tail + 1, 8) == kFooterRecord - 9 &&
           std::equal(kMagic.begin(), kMagic.end(), tail + kFooterRecord);
  }

  void end(bool truncated) {
    phase = Phase::done;
    in_chunk = false;
    status.finished = true;
    status.truncated = truncated;
  }

  // A record that the file's end cuts: a truncated file ends there, a complete one is corrupt.
  bool cut(std::uint64_t offset, const std::string& what) {
    if (complete)
      fail(what + " at " + at(offset) + " runs past the end of the file (" + std::to_string(size) + " bytes)");
    end(true);
    return false;
  }

  bool read_head(RecordHead& h) {
    h.offset = pos;
    if (size - pos < wire::kRecordPrefix) return cut(pos, "a record header");
    std::uint8_t prefix[wire::kRecordPrefix];
    read_at(pos, prefix, sizeof prefix);
    h.opcode = prefix[0];
    h.length = wire::load_le(prefix + 1, 8);
    if (h.opcode == 0) fail("invalid opcode 0x00 at " + at(pos));
    if (h.length > size - pos - wire::kRecordPrefix) return cut(pos, "the " + opcode_name(h.opcode) + " record");
    if (phase == Phase::data && h.opcode != static_cast<std::uint8_t>(Opcode::DataEnd))
      data_crc = crc32(data_crc, prefix, sizeof prefix);
    return true;
  }

  void finish_record(const RecordHead& h) {
    pos = h.offset + wire::kRecordPrefix + h.length;
    status.valid_bytes = pos;
  }

  void read_content(const RecordHead& h) {
    content.resize(static_cast<std::size_t>(h.length));
    read_at(h.offset + wire::kRecordPrefix, content.data(), content.size());
    if (phase == Phase::data && h.opcode != static_cast<std::uint8_t>(Opcode::DataEnd))
      data_crc = crc32(data_crc, content.data(), content.size());
    finish_record(h);
  }

  // A record the scan does not use (attachments, indexes): read in pieces, for the data CRC.
  void skip_content(const RecordHead& h) {
    if (phase == Phase::data) {
      skip_buffer.resize(kSkipPiece);
      for (std::uint64_t done = 0; done < h.length;) {
        const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(kSkipPiece, h.length - done));
        read_at(h.offset + wire::kRecordPrefix + done, skip_buffer.data(), n);
        data_crc = crc32(data_crc, skip_buffer.data(), n);
        done += n;
      }
    }
    finish_record(h);
  }

  // Runs a parse, turning a field past the record's end into an Error naming the record.
  template <typename F>
  void guarded(const RecordHead& h, F&& parse, const std::string& where = "") const {
    try {
      parse();
    } catch (const wire::Malformed& e) {
      fail("malformed " + opcode_name(h.opcode) + " record at " + (where.empty() ? at(h.offset) : where) + ": " +
           e.what());
    }
  }

  std::string chunk_where(const ChunkRecords& c, std::uint64_t record_pos) const {
    return "offset " + std::to_string(record_pos) + " of the records of the chunk at " + at(c.chunk_offset);
  }

  // Decompresses (or points at) the records of the Chunk record `h` whose content is `p`.
  ChunkRecords decode_chunk(const RecordHead& h, const std::uint8_t* p, std::uint64_t n,
                            std::vector<std::uint8_t>& buffer) const {
    std::uint64_t uncompressed_size = 0;
    std::uint32_t uncompressed_crc = 0;
    std::string compression;
    const std::uint8_t* records = nullptr;
    std::uint64_t records_size = 0;
    guarded(h, [&] {
      wire::In in(p, n);
      in.u64();  // message_start_time
      in.u64();  // message_end_time
      uncompressed_size = in.u64();
      uncompressed_crc = in.u32();
      compression = in.str();
      records_size = in.u64();
      records = in.take(records_size);
    });
    const std::string where = "the chunk at " + at(h.offset);
    ChunkRecords c;
    c.chunk_offset = h.offset;
    if (compression.empty()) {
      if (records_size != uncompressed_size)
        fail(where + ": its records have " + std::to_string(records_size) + " bytes, uncompressed_size says " +
             std::to_string(uncompressed_size));
      c.data = records;
    } else if (compression == "zstd") {
      // Checked before allocating: a corrupt uncompressed_size must not become a huge buffer.
      const unsigned long long frame_size = ZSTD_getFrameContentSize(records, records_size);
      if (frame_size == ZSTD_CONTENTSIZE_ERROR) fail(where + ": its records are not a zstd frame");
      if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size)
        fail(where + ": its zstd frame holds " + std::to_string(frame_size) + " bytes, uncompressed_size says " +
             std::to_string(uncompressed_size));
      if (uncompressed_size > kMaxChunkSize)
        fail(where + ": implausible uncompressed_size " + std::to_string(uncompressed_size));
      buffer.resize(static_cast<std::size_t>(uncompressed_size));
      const std::size_t got = ZSTD_decompressDCtx(dctx, buffer.data(), buffer.size(), records, records_size);
      if (ZSTD_isError(got) != 0u) fail(where + ": zstd decompression failed: " + ZSTD_getErrorName(got));
      if (got != uncompressed_size)
        fail(where + ": decompressed to " + std::to_string(got) + " bytes, uncompressed_size says " +
             std::to_string(uncompressed_size));
      c.data = buffer.data();
    } else {
      fail(where + ": unsupported compression \"" + compression + "\"");
    }
    c.size = uncompressed_size;
    if (uncompressed_crc != 0) {
      const std::uint32_t crc = crc32(0, c.data, c.size);
      if (crc != uncompressed_crc)
        fail(where + ": CRC mismatch: its records have CRC-32 " + hex32(crc) + ", uncompressed_crc says " +
             hex32(uncompressed_crc));
    }
    return c;
  }

  // The next message among the records of `c`; Schema and Channel records on the way are kept.
  bool next_in_chunk(ChunkRecords& c, Message& m, bool check_channel) {
    while (c.pos < c.size) {
      const std::uint64_t record_pos = c.pos;
      RecordHead h;
      h.offset = c.chunk_offset;
      if (c.size - c.pos < wire::kRecordPrefix)
        fail("a record header at " + chunk_where(c, record_pos) + " runs past the chunk's records");
      h.opcode = c.data[c.pos];
      h.length = wire::load_le(c.data + c.pos + 1, 8);
      if (h.opcode == 0) fail("invalid opcode 0x00 at " + chunk_where(c, record_pos));
      if (h.length > c.size - c.pos - wire::kRecordPrefix)
        fail("the " + opcode_name(h.opcode) + " record at " + chunk_where(c, record_pos) +
             " runs past the chunk's records");
      const std::uint8_t* p = c.data + c.pos + wire::kRecordPrefix;
      c.pos += wire::kRecordPrefix + h.length;
      const std::string where = chunk_where(c, record_pos);
      if (!dispatch_definition(h, p, where) && h.opcode == static_cast<std::uint8_t>(Opcode::Message)) {
        guarded(
            h, [&] { parse_message(p, h.length, m); }, where);
        if (check_channel) check_message_channel(m, where);
        return true;
      }
    }
    return false;
  }

  void check_message_channel(const Message& m, const std::string& where) const {
    if (channels.count(m.channel_id) == 0)
      fail("the message at " + where + " is on channel " + std::to_string(m.channel_id) +
           ", which no Channel record before it defines");
  }

  // Schema and Channel records, wherever they are; true when `h` was one.
  bool dispatch_definition(const RecordHead& h, const std::uint8_t* p, const std::string& where) {
    if (h.opcode == static_cast<std::uint8_t>(Opcode::Schema)) {
      guarded(
          h,
          [&] {
            Schema s = parse_schema(wire::In(p, h.length));
            if (s.id != 0) schemas[s.id] = std::move(s);  // id 0 is invalid: ignored, as the spec says
          },
          where);
      return true;
    }
    if (h.opcode == static_cast<std::uint8_t>(Opcode::Channel)) {
      guarded(
          h,
          [&] {
            Channel c = parse_channel(wire::In(p, h.length));
            channels[c.id] = std::move(c);
          },
          where);
      return true;
    }
    return false;
  }

  bool next(Message& m) {
    for (;;) {
      if (in_chunk) {
        if (next_in_chunk(chunk, m, true)) {
          ++status.messages;
          return true;
        }
        in_chunk = false;
      }
      if (phase == Phase::done) return false;
      RecordHead h;
      if (!read_head(h)) return false;
      if (phase == Phase::summary) {
        summary_record(h);
        continue;
      }
      const auto op = static_cast<Opcode>(h.opcode);
      switch (op) {
        case Opcode::Message:
          read_content(h);
          guarded(h, [&] { parse_message(content.data(), content.size(), m); });
          check_message_channel(m, at(h.offset));
          ++status.messages;
          return true;
        case Opcode::Chunk:
          read_content(h);
          chunk = decode_chunk(h, content.data(), content.size(), decompressed);
          in_chunk = true;
          ++status.chunks;
          break;
        case Opcode::Schema:
        case Opcode::Channel:
          read_content(h);
          dispatch_definition(h, content.data(), at(h.offset));
          break;
        case Opcode::DataEnd: {
          const std::uint32_t computed = data_crc;
          read_content(h);
          std::uint32_t stored = 0;
          guarded(h, [&] { stored = wire::In(content.data(), content.size()).u32(); });
          if (stored != 0 && stored != computed)
            fail("data section CRC mismatch: the bytes before the Data End record at " + at(h.offset) +
                 " have CRC-32 " + hex32(computed) + ", data_section_crc says " + hex32(stored));
          phase = Phase::summary;
          break;
        }
        case Opcode::Footer:  // a file without a Data End record
          footer_record(h);
          break;
        default:
          skip_content(h);
          break;
      }
    }
  }

  // The summary section as the scan passes it, up to the footer and the closing magic.
  void summary_record(const RecordHead& h) {
    if (h.opcode == static_cast<std::uint8_t>(Opcode::Footer)) {
      footer_record(h);
    } else if (h.opcode == static_cast<std::uint8_t>(Opcode::Statistics)) {
      read_content(h);
      guarded(h, [&] { status.statistics = parse_statistics(wire::In(content.data(), content.size())); });
    } else {
      skip_content(h);
    }
  }

  void footer_record(const RecordHead& h) {
    read_content(h);
    guarded(h, [&] { parse_footer(wire::In(content.data(), content.size())); });
    if (size - pos < kMagic.size()) {
      cut(pos, "the closing magic");
      return;
    }
    std::uint8_t magic[kMagic.size()];
    read_at(pos, magic, sizeof magic);
    if (!std::equal(kMagic.begin(), kMagic.end(), magic)) fail("bad closing magic at " + at(pos));
    status.valid_bytes = pos + kMagic.size();
    end(false);
  }

  std::optional<Summary> read_summary() const {
    if (!complete) return std::nullopt;
    const std::uint64_t footer_at = size - kMagic.size() - kFooterRecord;
    std::uint8_t footer[kFooterRecord];
    read_at(footer_at, footer, sizeof footer);
    Summary s;
    const RecordHead fh{static_cast<std::uint8_t>(Opcode::Footer), kFooterRecord - 9, footer_at};
    guarded(fh, [&] { s.footer = parse_footer(wire::In(footer + 9, kFooterRecord - 9)); });
    if (s.footer.summary_start == 0) return std::nullopt;
    if (s.footer.summary_start < kMagic.size() || s.footer.summary_start > footer_at)
      fail("the footer's summary_start " + std::to_string(s.footer.summary_start) + " is outside the file");
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(footer_at - s.footer.summary_start));
    read_at(s.footer.summary_start, bytes.data(), bytes.size());
    if (s.footer.summary_crc != 0) {
      // From the summary's first record through the footer's summary_offset_start field.
      const std::uint32_t crc = crc32(crc32(0, bytes.data(), bytes.size()), footer, kFooterRecord - 4);
      if (crc != s.footer.summary_crc)
        fail("summary CRC mismatch: the summary from " + at(s.footer.summary_start) + " has CRC-32 " + hex32(crc) +
             ", the footer's summary_crc says " + hex32(s.footer.summary_crc));
    }
    for (std::uint64_t p = 0; p < bytes.size();) {
      RecordHead h;
      h.offset = s.footer.summary_start + p;
      if (bytes.size() - p < wire::kRecordPrefix) fail("a record header at " + at(h.offset) + " runs into the footer");
      h.opcode = bytes[p];
      h.length = wire::load_le(bytes.data() + p + 1, 8);
      if (h.opcode == 0) fail("invalid opcode 0x00 at " + at(h.offset));
      if (h.length > bytes.size() - p - wire::kRecordPrefix)
        fail("the " + opcode_name(h.opcode) + " record at " + at(h.offset) + " runs into the footer");
      const wire::In in(bytes.data() + p + wire::kRecordPrefix, h.length);
      p += wire::kRecordPrefix + h.length;
      guarded(h, [&] {
        switch (static_cast<Opcode>(h.opcode)) {
          case Opcode::Schema: {
            Schema sc = parse_schema(in);
            if (sc.id != 0) s.schemas[sc.id] = std::move(sc);
            break;
          }
          case Opcode::Channel: {
            Channel c = parse_channel(in);
            s.channels[c.id] = std::move(c);
            break;
          }
          case Opcode::Statistics:
            s.statistics = parse_statistics(in);
            break;
          case Opcode::ChunkIndex:
            s.chunk_indexes.push_back(parse_chunk_index(in));
            break;
          case Opcode::SummaryOffset:
            s.summary_offsets.push_back(parse_summary_offset(in));
            break;
          default:
            break;  // attachment and metadata indexes, and records this library does not know
        }
      });
    }
    return s;
  }

  void read_chunk(const ChunkIndex& index, const std::function<void(const Message&)>& on_message) {
    RecordHead h;
    h.offset = index.chunk_start_offset;
    const std::string where = "the chunk index's chunk_start_offset " + std::to_string(h.offset);
    if (h.offset > size || size - h.offset < wire::kRecordPrefix) fail(where + " is past the end of the file");
    std::uint8_t prefix[wire::kRecordPrefix];
    read_at(h.offset, prefix, sizeof prefix);
    h.opcode = prefix[0];
    h.length = wire::load_le(prefix + 1, 8);
    if (h.opcode != static_cast<std::uint8_t>(Opcode::Chunk))
      fail(where + " points at " + opcode_name(h.opcode) + ", not at a Chunk record");
    if (h.length > size - h.offset - wire::kRecordPrefix || wire::kRecordPrefix + h.length != index.chunk_length)
      fail(where + ": the Chunk record there has " + std::to_string(h.length + wire::kRecordPrefix) +
           " bytes, chunk_length says " + std::to_string(index.chunk_length));
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(h.length));
    read_at(h.offset + wire::kRecordPrefix, bytes.data(), bytes.size());
    std::vector<std::uint8_t> buffer;
    ChunkRecords c = decode_chunk(h, bytes.data(), bytes.size(), buffer);
    Message m;
    while (next_in_chunk(c, m, false)) on_message(m);
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) { impl_->open(path); }
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

Reader::Impl& Reader::live() const {
  if (!impl_) throw Error("hexapod::mcap::Reader: used after it was moved from");
  return *impl_;
}

bool Reader::next(Message& out) { return live().next(out); }

ReadStatus Reader::read_all(const std::function<void(const Message&)>& on_message) {
  Impl& r = live();
  Message m;
  while (r.next(m)) on_message(m);
  return r.status;
}

const ReadStatus& Reader::status() const { return live().status; }
const Header& Reader::header() const { return live().header; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return live().schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return live().channels; }
bool Reader::complete() const { return live().complete; }
std::optional<Summary> Reader::read_summary() { return live().read_summary(); }
void Reader::read_chunk(const ChunkIndex& index, const std::function<void(const Message&)>& on_message) {
  live().read_chunk(index, on_message);
}
const std::string& Reader::path() const { return live().path; }

}  // namespace hexapod::mcap
