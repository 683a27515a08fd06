// hexapod::mcap: what the writer puts in a file comes back from the reader byte for byte; the
// summary's indexes point at the records they name; a recorder killed at any byte leaves a file
// that reads up to its last complete chunk; corruption is an error naming the offset.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <ostream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "hexapod/mcap/reader.hpp"
#include "hexapod/mcap/writer.hpp"
#include "ros2_samples.hpp"
#include "wait.hpp"

namespace hexapod::mcap {
// For gtest's test names.
void PrintTo(Compression c, std::ostream* os) { *os << (c == Compression::zstd ? "zstd" : "none"); }
}  // namespace hexapod::mcap

namespace mcap = hexapod::mcap;
namespace sample = hexapod::mcap::test;

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Written {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  Bytes data;
  bool operator==(const Written& o) const {
    return channel_id == o.channel_id && sequence == o.sequence && log_time == o.log_time &&
           publish_time == o.publish_time && data == o.data;
  }
};

class TempFile {
 public:
  explicit TempFile(const std::string& stem)
      : path_("/tmp/hexapod_mcap_test_" + std::to_string(::getpid()) + "_" + stem + ".mcap") {}
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::uint64_t le(const Bytes& b, std::uint64_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{b.at(at + i)} << (8 * i);
  return v;
}

void put_le(Bytes& b, std::uint64_t at, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) b.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

// The message of a fixed-seed sequence: JointState and Imu CDR on channels 1 and 2, and raw
// bytes of 0 to 4000 bytes (now and then 300 KB) on channel 3. Log times jitter (not monotonic).
std::vector<Written> make_messages(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Written> out;
  std::uint32_t seq[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    Written w;
    const auto pick = static_cast<unsigned>(rng() % 3);
    w.channel_id = static_cast<std::uint16_t>(pick + 1);
    w.sequence = seq[pick]++;
    w.log_time = 1700000000000000000ULL + i * 1000000ULL + rng() % 1500000U;
    w.publish_time = w.log_time - rng() % 100000U;
    if (pick == 0) {
      sample::joint_state(w.data, w.sequence, w.log_time);
    } else if (pick == 1) {
      sample::imu(w.data, w.sequence, w.log_time);
    } else {
      w.data.resize(i % 997 == 500 ? 300000 : rng() % 4001);
      for (auto& b : w.data) b = static_cast<std::uint8_t>(rng());
    }
    out.push_back(std::move(w));
  }
  return out;
}

const std::map<std::string, std::string> kQos = {{"offered_qos_profiles", sample::kOfferedQos}};

// Three channels (ids 1, 2, 3) with ros2msg schemas, then `messages`; close() unless told not to.
void write_file(mcap::Writer& w, const std::string& path, const mcap::WriterOptions& options,
                const std::vector<Written>& messages) {
  w.open(path, options);
  const auto js = w.add_schema("sensor_msgs/msg/JointState", "ros2msg", sample::joint_state_schema());
  const auto imu = w.add_schema("sensor_msgs/msg/Imu", "ros2msg", sample::imu_schema());
  const auto str = w.add_schema("std_msgs/msg/String", "ros2msg", sample::string_schema());
  ASSERT_EQ(w.add_channel(js, "/joint_states", "cdr", kQos), 1);
  ASSERT_EQ(w.add_channel(imu, "/imu", "cdr", kQos), 2);
  ASSERT_EQ(w.add_channel(str, "/hexapod/log", "cdr", {}), 3);
  for (const auto& m : messages)
    w.write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
}

void write_file(const std::string& path, const mcap::WriterOptions& options, const std::vector<Written>& messages) {
  mcap::Writer w;
  write_file(w, path, options, messages);
  w.close();
}

std::vector<Written> read_messages(mcap::Reader& r) {
  std::vector<Written> out;
  r.read_all([&](const mcap::Message& m) {
    out.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time, Bytes(m.data, m.data + m.size)});
  });
  return out;
}

// The message of the Error that `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const mcap::Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

mcap::WriterOptions with(mcap::Compression c, std::uint64_t chunk_size) {
  mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  o.flush_interval = std::chrono::milliseconds(0);
  return o;
}

class ByCompression : public ::testing::TestWithParam<mcap::Compression> {};

std::string compression_name(const ::testing::TestParamInfo<mcap::Compression>& info) {
  return info.param == mcap::Compression::zstd ? "zstd" : "none";
}

// --- Round trip ---------------------------------------------------------------------------------

TEST_P(ByCompression, EveryMessageComesBackInOrderByteForByte) {
  const TempFile f("roundtrip");
  const auto messages = make_messages(6000, 1);
  const auto t0 = std::chrono::steady_clock::now();
  write_file(f.path(), with(GetParam(), 1024 * 1024), messages);
  const auto t1 = std::chrono::steady_clock::now();

  mcap::Reader r(f.path());
  EXPECT_TRUE(r.complete());
  const auto got = read_messages(r);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_EQ(got.size(), messages.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], messages[i]) << "message " << i;
  EXPECT_FALSE(r.status().truncated);
  EXPECT_TRUE(r.status().finished);
  EXPECT_EQ(r.status().valid_bytes, read_bytes(f.path()).size());

  EXPECT_EQ(r.header().profile, "ros2");
  EXPECT_EQ(r.header().library, "hexapod-dds");
  ASSERT_EQ(r.schemas().size(), 3u);
  EXPECT_EQ(r.schemas().at(1).name, "sensor_msgs/msg/JointState");
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  const auto js = sample::joint_state_schema();
  EXPECT_EQ(r.schemas().at(1).data, Bytes(js.begin(), js.end()));
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(2).topic, "/imu");
  EXPECT_EQ(r.channels().at(2).schema_id, 2);
  EXPECT_EQ(r.channels().at(2).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(2).metadata, kQos);
  EXPECT_TRUE(r.channels().at(3).metadata.empty());

  // Statistics, as the scan passed them and through the footer.
  std::map<std::uint16_t, std::uint64_t> counts;
  std::uint64_t first = UINT64_MAX, last = 0;
  for (const auto& m : messages) {
    ++counts[m.channel_id];
    first = std::min(first, m.log_time);
    last = std::max(last, m.log_time);
  }
  ASSERT_TRUE(r.status().statistics.has_value());
  const auto summary = r.read_summary();
  ASSERT_TRUE(summary.has_value());
  ASSERT_TRUE(summary->statistics.has_value());
  for (const mcap::Statistics& s : {*r.status().statistics, *summary->statistics}) {
    EXPECT_EQ(s.message_count, messages.size());
    EXPECT_EQ(s.channel_message_counts, counts);
    EXPECT_EQ(s.schema_count, 3);
    EXPECT_EQ(s.channel_count, 3u);
    EXPECT_EQ(s.chunk_count, r.status().chunks);
    EXPECT_EQ(s.message_start_time, first);
    EXPECT_EQ(s.message_end_time, last);
  }
  EXPECT_EQ(summary->schemas.size(), 3u);
  EXPECT_EQ(summary->channels.size(), 3u);
  EXPECT_EQ(summary->channels.at(1).topic, "/joint_states");

  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::printf("[   info   ] %zu messages, %u chunks, %zu bytes; write %.1f ms, read %.1f ms\n", messages.size(),
              r.status().chunks, read_bytes(f.path()).size(), ms(t1 - t0), ms(t2 - t1));
}

// --- Chunks and their indexes -------------------------------------------------------------------

TEST_P(ByCompression, ChunkIndexesPointAtTheChunksAndTheirMessageIndexes) {
  const TempFile f("chunks");
  const auto messages = make_messages(3000, 2);
  write_file(f.path(), with(GetParam(), 4096), messages);
  const Bytes file = read_bytes(f.path());

  mcap::Reader r(f.path());
  const auto all = read_messages(r);
  ASSERT_EQ(all, messages);
  const auto summary = r.read_summary();
  ASSERT_TRUE(summary.has_value());
  const auto& indexes = summary->chunk_indexes;
  EXPECT_GT(indexes.size(), 100u);
  EXPECT_EQ(indexes.size(), r.status().chunks);
  EXPECT_EQ(summary->statistics->chunk_count, indexes.size());

  std::vector<Written> through_index;
  std::uint64_t expected_offset = 8 + 9 + le(file, 9, 8);  // the first chunk follows the Header
  for (const mcap::ChunkIndex& ci : indexes) {
    SCOPED_TRACE("chunk at " + std::to_string(ci.chunk_start_offset));
    EXPECT_EQ(ci.chunk_start_offset, expected_offset);
    ASSERT_EQ(file.at(ci.chunk_start_offset), static_cast<std::uint8_t>(mcap::Opcode::Chunk));
    ASSERT_EQ(9 + le(file, ci.chunk_start_offset + 1, 8), ci.chunk_length);
    EXPECT_EQ(ci.compression, GetParam() == mcap::Compression::zstd ? "zstd" : "");

    std::vector<Written> in_chunk;
    r.read_chunk(ci, [&](const mcap::Message& m) {
      in_chunk.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time, Bytes(m.data, m.data + m.size)});
    });
    ASSERT_FALSE(in_chunk.empty());
    std::uint64_t lo = UINT64_MAX, hi = 0;
    std::map<std::uint16_t, std::vector<std::uint64_t>> times;
    for (const auto& m : in_chunk) {
      lo = std::min(lo, m.log_time);
      hi = std::max(hi, m.log_time);
      times[m.channel_id].push_back(m.log_time);
    }
    EXPECT_EQ(ci.message_start_time, lo);
    EXPECT_EQ(ci.message_end_time, hi);

    // One Message Index record per channel of the chunk, right after it, in order of the offsets.
    ASSERT_EQ(ci.message_index_offsets.size(), times.size());
    std::uint64_t index_bytes = 0;
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      ASSERT_EQ(file.at(offset), static_cast<std::uint8_t>(mcap::Opcode::MessageIndex));
      EXPECT_EQ(le(file, offset + 9, 2), channel);
      const std::uint64_t entries = le(file, offset + 11, 4) / 16;
      ASSERT_EQ(entries, times[channel].size());
      for (std::uint64_t e = 0; e < entries; ++e) {
        const std::uint64_t entry = offset + 15 + e * 16;
        EXPECT_EQ(le(file, entry, 8), times[channel][e]);
        if (GetParam() == mcap::Compression::none) {
          // Uncompressed, the entry's offset lands on the Message record inside the file's chunk:
          // after the chunk's prefix and its fields (times 16, sizes 8, crc 4, "" 4, length 8).
          const std::uint64_t record = ci.chunk_start_offset + 9 + 40 + le(file, entry + 8, 8);
          EXPECT_EQ(file.at(record), static_cast<std::uint8_t>(mcap::Opcode::Message));
          EXPECT_EQ(le(file, record + 9, 2), channel);
          EXPECT_EQ(le(file, record + 15, 8), times[channel][e]);
        }
      }
      index_bytes += 9 + le(file, offset + 1, 8);
    }
    EXPECT_EQ(ci.message_index_length, index_bytes);
    std::uint64_t first_index = UINT64_MAX;
    for (const auto& entry : ci.message_index_offsets) first_index = std::min(first_index, entry.second);
    EXPECT_EQ(first_index, ci.chunk_start_offset + ci.chunk_length);
    EXPECT_EQ(ci.compressed_size + 9 + 40 + ci.compression.size(), ci.chunk_length);
    expected_offset = ci.chunk_start_offset + ci.chunk_length + ci.message_index_length;
    through_index.insert(through_index.end(), in_chunk.begin(), in_chunk.end());
  }
  EXPECT_EQ(through_index, messages);
  // The Data End record follows the last chunk's message indexes.
  EXPECT_EQ(file.at(expected_offset), static_cast<std::uint8_t>(mcap::Opcode::DataEnd));

  // Summary Offset records: one per group, each group all of its opcode.
  std::set<std::uint8_t> groups;
  for (const mcap::SummaryOffset& so : summary->summary_offsets) {
    groups.insert(so.group_opcode);
    std::uint64_t at = so.group_start;
    while (at < so.group_start + so.group_length) {
      ASSERT_EQ(file.at(at), so.group_opcode);
      at += 9 + le(file, at + 1, 8);
    }
    EXPECT_EQ(at, so.group_start + so.group_length);
  }
  EXPECT_EQ(groups, (std::set<std::uint8_t>{0x03, 0x04, 0x08, 0x0B}));
  std::printf("[   info   ] %zu messages, %zu chunks of 4 KiB, %zu bytes\n", messages.size(), indexes.size(),
              file.size());
}

INSTANTIATE_TEST_SUITE_P(Mcap, ByCompression, ::testing::Values(mcap::Compression::zstd, mcap::Compression::none),
                         compression_name);

// --- Kill safety --------------------------------------------------------------------------------

TEST(McapKillSafety, SigkilledRecorderLeavesItsCompleteChunks) {
  const TempFile f("sigkill");
  const auto messages = make_messages(3000, 3);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the recorder: writes, reports what is on disk, and is killed before close()
    ::close(fds[0]);
    mcap::Writer w;  // never destroyed: _exit() and SIGKILL skip its close()
    try {
      write_file(w, f.path(), with(mcap::Compression::zstd, 8192), messages);
    } catch (...) {
      ::_exit(1);
    }
    const mcap::WriterStats s = w.stats();
    if (::write(fds[1], &s, sizeof s) != static_cast<ssize_t>(sizeof s)) ::_exit(1);
    ::kill(::getpid(), SIGKILL);
    for (;;) ::pause();
  }
  ::close(fds[1]);
  mcap::WriterStats s;
  ASSERT_EQ(::read(fds[0], &s, sizeof s), static_cast<ssize_t>(sizeof s));
  ::close(fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  ASSERT_EQ(s.message_count, messages.size());
  EXPECT_GT(s.messages_on_disk, 0u);
  EXPECT_LT(s.messages_on_disk, messages.size());  // the open chunk died with the recorder

  mcap::Reader r(f.path());
  EXPECT_FALSE(r.complete());
  const auto got = read_messages(r);
  EXPECT_TRUE(r.status().truncated);
  EXPECT_EQ(r.status().chunks, s.chunk_count);
  EXPECT_EQ(r.status().valid_bytes, s.bytes_written);
  ASSERT_EQ(got.size(), s.messages_on_disk);
  EXPECT_TRUE(std::equal(got.begin(), got.end(), messages.begin()));
  EXPECT_FALSE(r.read_summary().has_value());
  std::printf("[   info   ] killed after %zu messages: %llu on disk in %u chunks, %llu bytes\n", messages.size(),
              static_cast<unsigned long long>(s.messages_on_disk), s.chunk_count,
              static_cast<unsigned long long>(s.bytes_written));
}

TEST(McapKillSafety, AFileCutAtAnyByteReadsUpToItsLastCompleteChunk) {
  const TempFile f("whole"), cut("cut");
  const auto messages = make_messages(400, 4);
  write_file(f.path(), with(mcap::Compression::zstd, 2048), messages);
  const Bytes file = read_bytes(f.path());
  const auto summary = mcap::Reader(f.path()).read_summary();
  ASSERT_TRUE(summary.has_value());

  // Where each chunk ends, and how many messages the chunks up to it hold.
  std::vector<std::pair<std::uint64_t, std::size_t>> chunk_ends;
  std::set<std::uint64_t> cuts;
  std::size_t total = 0;
  {
    mcap::Reader r(f.path());
    for (const auto& ci : summary->chunk_indexes) {
      r.read_chunk(ci, [&](const mcap::Message&) { ++total; });
      const std::uint64_t end = ci.chunk_start_offset + ci.chunk_length;
      chunk_ends.emplace_back(end, total);
      for (const std::uint64_t b : {ci.chunk_start_offset, end, end + ci.message_index_length})
        cuts.insert({b - 1, b, b + 1});
    }
  }
  ASSERT_EQ(total, messages.size());
  for (std::uint64_t c = 0; c < 64; ++c) cuts.insert(c);  // the magic and the Header
  for (std::uint64_t c = 0; c < file.size(); c += 307) cuts.insert(c);
  for (std::uint64_t c = summary->footer.summary_start - 20; c < file.size(); c += 23) cuts.insert(c);
  for (std::uint64_t c = file.size() - 120; c < file.size(); ++c) cuts.insert(c);  // Summary Offsets, Footer

  // One copy, cut shorter and shorter.
  write_bytes(cut.path(), file);
  int checked = 0;
  for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) {
    const std::uint64_t at = *it;
    if (at >= file.size()) continue;
    SCOPED_TRACE("cut at " + std::to_string(at) + " of " + std::to_string(file.size()));
    ASSERT_EQ(::truncate(cut.path().c_str(), static_cast<off_t>(at)), 0);
    std::size_t expected = 0;
    for (const auto& [end, n] : chunk_ends) expected = end <= at ? n : expected;
    std::vector<Written> got;
    const std::string error = error_of([&] {
      mcap::Reader r(cut.path());
      got = read_messages(r);
      EXPECT_TRUE(r.status().truncated);
      EXPECT_LE(r.status().valid_bytes, at);
      EXPECT_FALSE(r.read_summary().has_value());
    });
    ASSERT_EQ(error, "");
    ASSERT_EQ(got.size(), expected);
    ASSERT_TRUE(std::equal(got.begin(), got.end(), messages.begin()));
    ++checked;
  }
  std::printf("[   info   ] %d cuts of a %zu-byte file with %zu chunks all read\n", checked, file.size(),
              chunk_ends.size());
}

// --- Corruption ---------------------------------------------------------------------------------

struct CorruptCase {
  const TempFile f{"corrupt"};
  std::vector<Written> messages = make_messages(300, 5);
  Bytes file;
  mcap::Summary summary;
  explicit CorruptCase(mcap::Compression c) {
    write_file(f.path(), with(c, 4096), messages);
    file = read_bytes(f.path());
    summary = *mcap::Reader(f.path()).read_summary();
  }
  std::string read_error(const Bytes& changed) const {
    write_bytes(f.path(), changed);
    return error_of([&] {
      mcap::Reader r(f.path());
      read_messages(r);
    });
  }
};

TEST(McapCorruption, AFlippedByteInAnUncompressedChunkIsACrcErrorAtItsOffset) {
  CorruptCase c(mcap::Compression::none);
  const mcap::ChunkIndex& ci = c.summary.chunk_indexes.at(2);
  Bytes bad = c.file;
  bad.at(ci.chunk_start_offset + ci.chunk_length - 10) ^= 0x20;
  const std::string error = c.read_error(bad);
  EXPECT_TRUE(contains(error, "CRC mismatch")) << error;
  EXPECT_TRUE(contains(error, "chunk at offset " + std::to_string(ci.chunk_start_offset))) << error;
  EXPECT_TRUE(contains(error, c.f.path())) << error;
}

TEST(McapCorruption, AFlippedByteInACompressedChunkIsAnErrorAtItsOffset) {
  CorruptCase c(mcap::Compression::zstd);
  const mcap::ChunkIndex& ci = c.summary.chunk_indexes.at(1);
  for (const std::uint64_t from_end : {3, 40, 200}) {
    Bytes bad = c.file;
    bad.at(ci.chunk_start_offset + ci.chunk_length - from_end) ^= 0x01;
    const std::string error = c.read_error(bad);
    EXPECT_TRUE(contains(error, "chunk at offset " + std::to_string(ci.chunk_start_offset))) << error;
  }
}

TEST(McapCorruption, AFlippedByteOutsideTheChunksIsADataSectionCrcError) {
  CorruptCase c(mcap::Compression::zstd);
  const mcap::ChunkIndex& ci = c.summary.chunk_indexes.at(0);
  Bytes bad = c.file;
  bad.at(ci.message_index_offsets.begin()->second + 15) ^= 0x01;  // a log_time of a Message Index
  const std::string error = c.read_error(bad);
  EXPECT_TRUE(contains(error, "data section CRC mismatch")) << error;
}

TEST(McapCorruption, ARecordLengthPastTheEndOfACompleteFileIsAnError) {
  CorruptCase c(mcap::Compression::zstd);
  const std::uint64_t index = c.summary.chunk_indexes.at(0).message_index_offsets.begin()->second;
  Bytes bad = c.file;
  put_le(bad, index + 1, 1ULL << 40, 8);
  const std::string error = c.read_error(bad);
  EXPECT_TRUE(contains(error, "MessageIndex record at offset " + std::to_string(index) + " runs past the end"))
      << error;
}

TEST(McapCorruption, AMessageRecordTooShortForItsFieldsIsAnError) {
  CorruptCase c(mcap::Compression::none);
  const mcap::ChunkIndex& ci = c.summary.chunk_indexes.at(0);
  Bytes bad = c.file;
  put_le(bad, ci.chunk_start_offset + 9 + 24, 0, 4);  // uncompressed_crc 0: no CRC check
  // The first chunk holds the three Schema and three Channel records, then messages.
  std::uint64_t record = ci.chunk_start_offset + 9 + 40;
  for (int i = 0; i < 6; ++i) record += 9 + le(bad, record + 1, 8);
  ASSERT_EQ(bad.at(record), static_cast<std::uint8_t>(mcap::Opcode::Message));
  put_le(bad, record + 1, 5, 8);
  const std::string error = c.read_error(bad);
  EXPECT_TRUE(contains(error, "malformed Message record")) << error;
  EXPECT_TRUE(contains(error, "chunk at offset " + std::to_string(ci.chunk_start_offset))) << error;
}

TEST(McapCorruption, AZeroOpcodeIsAnError) {
  CorruptCase c(mcap::Compression::zstd);
  const std::uint64_t at = c.summary.chunk_indexes.at(3).chunk_start_offset;
  Bytes bad = c.file;
  bad.at(at) = 0;
  const std::string error = c.read_error(bad);
  EXPECT_TRUE(contains(error, "invalid opcode 0x00 at offset " + std::to_string(at))) << error;
}

TEST(McapCorruption, AGarbageFileIsNotAnMcapFile) {
  const TempFile f("garbage");
  for (const std::string text : {"this is not an MCAP file, only text\n", "ab"}) {
    write_bytes(f.path(), Bytes(text.begin(), text.end()));
    const std::string error = error_of([&] { mcap::Reader r(f.path()); });
    EXPECT_TRUE(contains(error, "not an MCAP file")) << error;
    EXPECT_TRUE(contains(error, f.path())) << error;
  }
  Bytes magic_then_message(mcap::kMagic.begin(), mcap::kMagic.end());
  magic_then_message.insert(magic_then_message.end(), {0x05, 0, 0, 0, 0, 0, 0, 0, 0});
  write_bytes(f.path(), magic_then_message);
  const std::string error = error_of([&] { mcap::Reader r(f.path()); });
  EXPECT_TRUE(contains(error, "not an MCAP file: the record at offset 8 is Message, not a Header")) << error;
  EXPECT_TRUE(contains(error_of([&] { mcap::Reader r("/nonexistent/x.mcap"); }), "/nonexistent/x.mcap: cannot open"));
}

TEST(McapCorruption, ASummaryCrcMismatchIsAnError) {
  CorruptCase c(mcap::Compression::zstd);
  Bytes bad = c.file;
  bad.at(c.summary.footer.summary_start + 16) ^= 0x01;  // inside the first Schema record's name
  write_bytes(c.f.path(), bad);
  const std::string error = error_of([&] { mcap::Reader(c.f.path()).read_summary(); });
  EXPECT_TRUE(contains(error, "summary CRC mismatch")) << error;
}

// --- Files of other writers ---------------------------------------------------------------------

// Records by hand, as the spec lays them out.
struct Records {
  Bytes b{mcap::kMagic.begin(), mcap::kMagic.end()};
  void record(std::uint8_t op, const Bytes& content) {
    b.push_back(op);
    for (std::size_t i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(content.size() >> (8 * i)));
    b.insert(b.end(), content.begin(), content.end());
  }
  static void u(Bytes& c, std::uint64_t v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) c.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  static void s(Bytes& c, const std::string& text) {
    u(c, text.size(), 4);
    c.insert(c.end(), text.begin(), text.end());
  }
};

TEST(McapReader, ReadsMessagesOutsideChunksAndSkipsRecordsItDoesNotKnow) {
  const TempFile f("unchunked");
  Records r;
  Bytes header, schema, channel, message, extension(100, 0xAB), data_end, footer;
  Records::s(header, "");
  Records::s(header, "handmade");
  Records::u(schema, 1, 2);
  Records::s(schema, "std_msgs/msg/String");
  Records::s(schema, "ros2msg");
  Records::s(schema, sample::string_schema());
  Records::u(channel, 4, 2);  // channel id 4
  Records::u(channel, 1, 2);
  Records::s(channel, "/log");
  Records::s(channel, "cdr");
  Records::u(channel, 0, 4);  // no metadata
  Records::u(message, 4, 2);
  Records::u(message, 77, 4);
  Records::u(message, 1000, 8);
  Records::u(message, 990, 8);
  message.insert(message.end(), {1, 2, 3});
  Records::u(data_end, 0, 4);  // no data section CRC
  Records::u(footer, 0, 8);  // summary_start: no summary
  Records::u(footer, 0, 8);  // summary_offset_start
  Records::u(footer, 0, 4);  // summary_crc
  r.record(0x01, header);
  r.record(0x03, schema);
  r.record(0x04, channel);
  r.record(0x80, extension);  // an application's own record
  r.record(0x05, message);
  r.record(0x0F, data_end);
  r.record(0x02, footer);
  r.b.insert(r.b.end(), mcap::kMagic.begin(), mcap::kMagic.end());
  write_bytes(f.path(), r.b);

  mcap::Reader reader(f.path());
  EXPECT_TRUE(reader.complete());
  const auto got = read_messages(reader);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (Written{4, 77, 1000, 990, {1, 2, 3}}));
  EXPECT_EQ(reader.header().library, "handmade");
  EXPECT_EQ(reader.channels().at(4).topic, "/log");
  EXPECT_FALSE(reader.status().truncated);
  EXPECT_EQ(reader.status().chunks, 0u);
  EXPECT_FALSE(reader.read_summary().has_value());  // summary_start 0: none
}

// --- The writer ---------------------------------------------------------------------------------

TEST(McapWriter, MisuseIsAnErrorNamingTheFile) {
  const TempFile f("misuse");
  mcap::Writer w(f.path());
  const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", sample::string_schema());
  const auto ch = w.add_channel(s, "/log", "cdr");
  const std::uint8_t byte = 1;
  EXPECT_TRUE(contains(error_of([&] { w.write(7, 0, 0, 0, &byte, 1); }), f.path() + ": write: unknown channel id 7"));
  EXPECT_TRUE(contains(error_of([&] { w.write(0, 0, 0, 0, &byte, 1); }), "unknown channel id 0"));
  EXPECT_TRUE(contains(error_of([&] { w.add_channel(9, "/x", "cdr"); }), "unknown schema id 9"));
  EXPECT_TRUE(contains(error_of([&] { w.write(ch, 0, 0, 0, nullptr, 4); }), "null data"));
  EXPECT_TRUE(contains(error_of([&] { w.open(f.path()); }), "already open"));
  EXPECT_EQ(w.add_channel(0, "/schemaless", "json"), 2);  // schema id 0: no schema
  w.write(ch, 0, 5, 5, nullptr, 0);
  w.close();
  w.close();
  EXPECT_TRUE(contains(error_of([&] { w.write(ch, 1, 0, 0, &byte, 1); }), "not open"));
  EXPECT_TRUE(contains(error_of([&] { w.add_schema("a", "b", "c"); }), "not open"));

  mcap::Reader r(f.path());
  EXPECT_EQ(read_messages(r).size(), 1u);
  EXPECT_EQ(r.channels().at(2).schema_id, 0);

  EXPECT_TRUE(contains(error_of([] { mcap::Writer bad("/nonexistent/dir/x.mcap"); }),
                       "/nonexistent/dir/x.mcap: cannot open for writing: No such file or directory"));
  mcap::Writer moved(f.path());
  mcap::Writer taker(std::move(moved));
  EXPECT_FALSE(moved.is_open());  // NOLINT(bugprone-use-after-move): what a moved-from writer says
  EXPECT_TRUE(contains(error_of([&] { moved.add_schema("a", "b", "c"); }), "moved from"));
  EXPECT_TRUE(taker.is_open());
}

TEST(McapWriter, AFullDiskIsAWriteError) {
  // /dev/full takes the open and refuses every write with ENOSPC.
  const std::string error = error_of([] { mcap::Writer w("/dev/full"); });
  EXPECT_TRUE(contains(error, "/dev/full: write failed at offset 0: No space left on device")) << error;
}

TEST(McapWriter, AnEmptyRecordingIsAValidFile) {
  const TempFile f("empty");
  mcap::Writer(f.path()).close();
  mcap::Reader r(f.path());
  EXPECT_TRUE(read_messages(r).empty());
  EXPECT_FALSE(r.status().truncated);
  ASSERT_TRUE(r.status().statistics.has_value());
  EXPECT_EQ(r.status().statistics->message_count, 0u);
  EXPECT_EQ(r.status().statistics->chunk_count, 0u);
  EXPECT_TRUE(r.read_summary().has_value());
}

TEST(McapWriter, AChunkOpenLongerThanTheFlushIntervalReachesTheDisk) {
  const TempFile f("interval");
  mcap::WriterOptions o;
  o.flush_interval = std::chrono::milliseconds(30);
  mcap::Writer w(f.path(), o);
  const auto ch = w.add_channel(w.add_schema("std_msgs/msg/String", "ros2msg", sample::string_schema()), "/log", "cdr");
  Bytes payload;
  sample::string_msg(payload, 0);
  w.write(ch, 0, 1, 1, payload.data(), payload.size());
  EXPECT_EQ(w.stats().chunk_count, 0u);
  hexapod::test::hold_for(std::chrono::milliseconds(50));  // fixed: the chunk stays open past the 30 ms interval
  w.write(ch, 1, 2, 2, payload.data(), payload.size());
  EXPECT_EQ(w.stats().chunk_count, 1u);
  EXPECT_EQ(w.stats().messages_on_disk, 2u);
  w.write(ch, 2, 3, 3, payload.data(), payload.size());
  w.flush();
  EXPECT_EQ(w.stats().messages_on_disk, 3u);
  {  // what a reader finds while the recorder runs
    mcap::Reader r(f.path());
    EXPECT_EQ(read_messages(r).size(), 3u);
    EXPECT_TRUE(r.status().truncated);
  }
}

TEST(McapWriter, SteadyStateWritesDoNotAllocatePerMessage) {
  const TempFile f("alloc");
  mcap::Writer w(f.path(), with(mcap::Compression::zstd, 64 * 1024));
  const auto ch = w.add_channel(w.add_schema("sensor_msgs/msg/Imu", "ros2msg", sample::imu_schema()), "/imu", "cdr");
  Bytes payload;
  sample::imu(payload, 0, 0);
  std::uint32_t seq = 0;
  for (; seq < 5000; ++seq) w.write(ch, seq, seq, seq, payload.data(), payload.size());  // buffers grow
  const auto chunks_before = w.stats().chunk_count;
  hexapod::test::alloc_counting(true);
  for (; seq < 10000; ++seq) w.write(ch, seq, seq, seq, payload.data(), payload.size());
  hexapod::test::alloc_counting(false);
  const auto allocations = hexapod::test::allocations();
  const auto chunks = w.stats().chunk_count - chunks_before;
  EXPECT_GT(chunks, 10u);
  // Only the summary's Chunk Index buffer grows (doubling): far fewer than one a chunk.
  EXPECT_LE(allocations, 2u);
  std::printf("[   info   ] 5000 messages, %u chunks closed: %zu heap allocations\n", chunks, allocations);
}

}  // namespace
