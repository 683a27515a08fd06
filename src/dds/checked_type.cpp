#include "hexapod/dds/checked_type.hpp"

#include <cstddef>

#include <fastdds/rtps/common/CacheChange.h>

namespace hexapod::dds {

namespace {
thread_local Rejection t_last = Rejection::kNone;
thread_local bool t_in_take = false;
thread_local std::vector<RefusedSample> t_refused;
constexpr std::size_t kMaxRefusedPerTake = 1024;  // a take returns one sample; Fast DDS skips at most the history

// Where CacheChange_t keeps its payload (offsetof is not defined for a type with virtual members).
std::ptrdiff_t payload_offset() {
  static const std::ptrdiff_t offset = [] {
    eprosima::fastrtps::rtps::CacheChange_t c;
    return reinterpret_cast<const char*>(&c.serializedPayload) - reinterpret_cast<const char*>(&c);
  }();
  return offset;
}
}  // namespace

TakeScope::TakeScope() noexcept {
  t_in_take = true;
  t_refused.clear();
}
TakeScope::~TakeScope() {
  t_in_take = false;
  t_refused.clear();
}
const std::vector<RefusedSample>& TakeScope::refused() const noexcept { return t_refused; }

const char* to_string(Rejection r) noexcept {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kTooShort: return "too_short";
    case Rejection::kXcdr2: return "xcdr2";
    case Rejection::kParameterList: return "pl_cdr";
    case Rejection::kNotCdr: return "not_cdr";
    case Rejection::kTruncated: return "truncated";
    case Rejection::kBadValue: return "bad_value";
    case Rejection::kLeftOver: return "left_over";
    case Rejection::kTooLarge: return "too_large";
    case Rejection::kUnreadable: return "unreadable";
  }
  return "unreadable";
}

const char* describe(Rejection r) noexcept {
  switch (r) {
    case Rejection::kNone: return "accepted";
    case Rejection::kTooShort: return "shorter than the 4-byte encapsulation header";
    case Rejection::kXcdr2:
      return "XCDR2 encapsulation; the robot reads XCDR1 (CDR_LE/CDR_BE) as ROS 2 does: set the writer's data "
             "representation to XCDR1";
    case Rejection::kParameterList: return "PL_CDR (mutable type) encapsulation; the robot's types are final, plain CDR";
    case Rejection::kNotCdr: return "encapsulation is not CDR (not a sample of this type, or corrupt)";
    case Rejection::kTruncated:
      return "ends before the type does (truncated, a length beyond the payload, or an older, shorter layout of the type)";
    case Rejection::kBadValue: return "holds a value the type cannot (a bool byte other than 0 or 1)";
    case Rejection::kLeftOver: return "has bytes after the type's last field (another, longer layout of the type)";
    case Rejection::kTooLarge: return "needs more memory than could be allocated";
    case Rejection::kUnreadable: return "could not be read";
  }
  return "could not be read";
}

Rejection last_rejection() noexcept { return t_last; }
void clear_rejection() noexcept { t_last = Rejection::kNone; }

namespace detail {

void set_rejection(const eprosima::fastrtps::rtps::SerializedPayload_t* payload, Rejection r) noexcept {
  t_last = r;
  if (r == Rejection::kNone || !t_in_take || payload == nullptr || t_refused.size() >= kMaxRefusedPerTake) return;
  // Inside DataReader::take the payload is a cache change's own member: its writer and sequence
  // number are the change's.
  const auto* change = reinterpret_cast<const eprosima::fastrtps::rtps::CacheChange_t*>(
      reinterpret_cast<const char*>(payload) - payload_offset());
  RefusedSample refused;
  refused.id.writer_guid(change->writerGUID);
  refused.id.sequence_number(change->sequenceNumber);
  refused.why = r;
  try {
    t_refused.push_back(refused);
  } catch (...) {  // no memory: the sample is still dropped, only not counted
  }
}

Rejection check_encapsulation(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) noexcept {
  if (payload.data == nullptr || payload.length < 4) return Rejection::kTooShort;
  // RTPS 2.3 10.2: the identifier is two octets, big-endian, whatever the body's endianness.
  const unsigned id = (static_cast<unsigned>(payload.data[0]) << 8) | payload.data[1];
  switch (id) {
    case 0x0000:  // CDR_BE
    case 0x0001:  // CDR_LE
      return Rejection::kNone;
    case 0x0002:  // PL_CDR_BE
    case 0x0003:  // PL_CDR_LE
      return Rejection::kParameterList;
    case 0x0010: case 0x0011:  // CDR2_BE/LE (PLAIN_CDR2), DDS-XTypes 1.3 7.6.3.1.2
    case 0x0012: case 0x0013:  // PL_CDR2_BE/LE
    case 0x0014: case 0x0015:  // D_CDR2_BE/LE (DELIMITED_CDR2)
    case 0x0006: case 0x0007:  // Fast CDR 2's own numbers for the same three
    case 0x0008: case 0x0009:
    case 0x000a: case 0x000b:
      return Rejection::kXcdr2;
    default:
      return Rejection::kNotCdr;
  }
}

Rejection check_rest(std::uint32_t length, std::size_t consumed) noexcept {
  if (consumed > length) return Rejection::kTruncated;
  return length - consumed > 3 ? Rejection::kLeftOver : Rejection::kNone;
}

}  // namespace detail
}  // namespace hexapod::dds
