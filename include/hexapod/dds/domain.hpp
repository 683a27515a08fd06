// ROS_DOMAIN_ID, as ROS 2 reads it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hexapod::dds {

// Largest domain id the default RTPS port mapping allows on UDP (7400 + 250 * id + offsets < 65536).
inline constexpr std::uint32_t kMaxDomainId = 232;

// Parses a domain id: decimal digits only (surrounding blanks allowed), 0..kMaxDomainId.
// Throws DdsError naming the text otherwise.
std::uint32_t parse_domain_id(std::string_view text);

// ROS_DOMAIN_ID from the environment; 0 when unset or empty (as in ROS 2). Throws DdsError when set
// to anything parse_domain_id rejects.
std::uint32_t domain_id_from_env();

// The UDP ports of a domain under the default RTPS mapping: 7400 + 250 * id up to 249 above.
struct PortRange {
  std::uint32_t first = 0, last = 0;
};
PortRange domain_ports(std::uint32_t domain_id);

// Linux's ephemeral port range (/proc/sys/net/ipv4/ip_local_port_range); nullopt when unreadable.
std::optional<PortRange> ephemeral_ports();

// Why a domain is unsafe, or empty: its ports overlap the ephemeral range, where the socket of any
// program may hold a port this domain's participants need. Fast DDS 2.9 does not check the domain
// of the announcements it receives, so a port shared by mistake joins two domains (ROS 2 advises
// 0-101 or 215-232 on Linux for this reason; 101 is safe only for its first 54 participants).
std::string ephemeral_overlap(std::uint32_t domain_id, const std::optional<PortRange>& ephemeral);

}  // namespace hexapod::dds
