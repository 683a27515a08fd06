// MCAP (https://mcap.dev/spec, major version 0): the opcodes and the records that the writer and
// the reader share. Field names are the specification's; times are nanoseconds (Timestamp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::mcap {

// Every failure of this library: the message names the file and, when reading, the byte offset.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// 0x89 "MCAP" '0' "\r\n": at the start and at the end of a file.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// The name of an opcode for messages ("opcode 0x42" for one this library does not know).
std::string opcode_name(std::uint8_t opcode);

// Chunk compression: "zstd" or "" (none) in the file.
enum class Compression { none, zstd };

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;  // never 0 in a file
  std::string name;      // ros2msg: "sensor_msgs/msg/JointState"
  std::string encoding;  // "ros2msg"; "" means no schema
  std::vector<std::uint8_t> data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // "cdr" for ROS 2
  std::map<std::string, std::string> metadata;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;                          // of the Chunk record, from the start of the file
  std::uint64_t chunk_length = 0;                                // of the whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel id -> file offset
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

// One Message record. `data` points into the reader's buffer: valid until the next message.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

}  // namespace hexapod::mcap
