// Type support that no payload can crash. fastddsgen 2.3's PubSubType::deserialize catches only
// NotEnoughMemoryException: the BadParamException of a non-CDR encapsulation (XCDR2 from a newer
// stack, or garbage) or of a bool byte other than 0/1 left take() and killed the process. And
// Fast DDS 2.9 ignores deserialize()'s result, handing a half-read sample over as valid.
//
// Checked<> reads the payload itself, catches every exception and refuses bytes left after the
// last field (another layout of the type). Fast DDS 2.9 drops a sample whose deserialize() fails
// inside take() and goes on to the next one, so Reader cannot see it: within a Reader's take
// (a TakeScope on this thread) Checked<> notes each refusal with the writer and sequence number of
// its cache change, and Reader counts them when take() returns. Fast DDS deserialises inside
// take, on the caller's thread, from the change's own payload.
#pragma once

#include <cstdint>
#include <new>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/BadParamException.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>
#include <fastdds/rtps/common/SampleIdentity.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <vector>

namespace hexapod::dds {

enum class Rejection : std::uint8_t {
  kNone,
  kTooShort,           // less than the 4-byte encapsulation header
  kXcdr2,              // PLAIN_CDR2, PL_CDR2 or DELIMITED_CDR2
  kParameterList,      // PL_CDR: XCDR1 of a mutable type
  kNotCdr,             // any other encapsulation id
  kTruncated,          // ends before the type does (or a length larger than what is left)
  kBadValue,           // a value the type cannot hold (a bool byte other than 0 or 1)
  kLeftOver,           // bytes after the last field: a longer layout of the type
  kTooLarge,           // allocation failed
  kUnreadable,         // any other failure
};
inline constexpr int kRejectionKinds = 10;

// Short name for counters and JSON ("xcdr2", "truncated" ...).
const char* to_string(Rejection r) noexcept;
// One sentence for a person: what the payload was and what to fix.
const char* describe(Rejection r) noexcept;

// The verdict of the last Checked<>::deserialize on this thread, and its reset.
Rejection last_rejection() noexcept;
void clear_rejection() noexcept;

// A sample refused inside a TakeScope.
struct RefusedSample {
  eprosima::fastrtps::rtps::SampleIdentity id;  // its writer and sequence number
  Rejection why = Rejection::kNone;
};

// While one lives on a thread, Checked<>::deserialize takes its payload for a cache change's own
// (what DataReader::take passes) and notes refusals; refused() lists them. Not nested.
class TakeScope {
 public:
  TakeScope() noexcept;
  ~TakeScope();
  TakeScope(const TakeScope&) = delete;
  TakeScope& operator=(const TakeScope&) = delete;
  const std::vector<RefusedSample>& refused() const noexcept;
};

namespace detail {
// The verdict, noted with the payload's cache change inside a TakeScope.
void set_rejection(const eprosima::fastrtps::rtps::SerializedPayload_t* payload, Rejection r) noexcept;
// Encapsulation header of a payload: kNone for CDR_BE or CDR_LE (XCDR1, what ROS 2 sends).
Rejection check_encapsulation(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) noexcept;
// After the last field: a writer may pad to 4 bytes, more than that is another layout.
Rejection check_rest(std::uint32_t length, std::size_t consumed) noexcept;
}  // namespace detail

// Reads `payload` into `out`; kNone on success. On failure `out` may be partly overwritten.
template <class T>
Rejection deserialize_checked(eprosima::fastrtps::rtps::SerializedPayload_t& payload, T& out) noexcept {
  const Rejection header = detail::check_encapsulation(payload);
  if (header != Rejection::kNone) return header;
  try {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    payload.encapsulation = cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    out.deserialize(cdr);
    return detail::check_rest(payload.length, cdr.getSerializedDataLength());
  } catch (const eprosima::fastcdr::exception::NotEnoughMemoryException&) {
    return Rejection::kTruncated;
  } catch (const eprosima::fastcdr::exception::BadParamException&) {
    return Rejection::kBadValue;
  } catch (const std::bad_alloc&) {
    return Rejection::kTooLarge;
  } catch (...) {
    return Rejection::kUnreadable;
  }
}

// The generated TopicDataType `Generated` of T with a deserialize that cannot throw.
template <class Generated, class T>
class Checked final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    const Rejection r = payload == nullptr || data == nullptr ? Rejection::kUnreadable
                                                               : deserialize_checked(*payload, *static_cast<T*>(data));
    detail::set_rejection(payload, r);
    return r == Rejection::kNone;
  }
};

}  // namespace hexapod::dds
