// CRC-32 as MCAP uses it (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32()).
#pragma once

#include <cstddef>
#include <cstdint>

namespace hexapod::mcap {

// The CRC of `data` continuing from `crc` (0 to start): crc32(crc32(0, a), b) is the CRC of a
// then b.
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace hexapod::mcap
