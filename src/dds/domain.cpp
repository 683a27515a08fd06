#include "hexapod/dds/domain.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

#include "hexapod/dds/error.hpp"

namespace hexapod::dds {

std::uint32_t parse_domain_id(std::string_view text) {
  const std::string quoted = "'" + std::string(text) + "'";
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  if (text.empty() || text.size() > 9) {
    throw DdsError("ROS_DOMAIN_ID " + quoted + " is not a domain id (0.." + std::to_string(kMaxDomainId) + ")");
  }
  std::uint32_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') {
      throw DdsError("ROS_DOMAIN_ID " + quoted + " is not a domain id (0.." + std::to_string(kMaxDomainId) + ")");
    }
    value = value * 10 + static_cast<std::uint32_t>(c - '0');
  }
  if (value > kMaxDomainId) {
    throw DdsError("ROS_DOMAIN_ID " + quoted + " is out of range (0.." + std::to_string(kMaxDomainId) + ")");
  }
  return value;
}

std::uint32_t domain_id_from_env() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (text == nullptr || *text == '\0') return 0;
  return parse_domain_id(text);
}

PortRange domain_ports(std::uint32_t domain_id) {
  const std::uint32_t first = 7400 + 250 * domain_id;
  return {first, first + 249};
}

std::optional<PortRange> ephemeral_ports() {
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  PortRange r;
  if (!(in >> r.first >> r.last) || r.first > r.last) return std::nullopt;
  return r;
}

std::string ephemeral_overlap(std::uint32_t domain_id, const std::optional<PortRange>& ephemeral) {
  if (!ephemeral) return "";
  const PortRange d = domain_ports(domain_id);
  if (d.last < ephemeral->first || d.first > ephemeral->last) return "";
  return "DDS domain " + std::to_string(domain_id) + " uses UDP ports " + std::to_string(d.first) + "-" +
         std::to_string(d.last) + ", inside this host's ephemeral range " + std::to_string(ephemeral->first) + "-" +
         std::to_string(ephemeral->last) +
         ": another program's socket may take one of them, and Fast DDS then misses or mixes up peers; "
         "use a domain whose ports lie outside it (with Linux's default range: 0-100 or 215-232)";
}

}  // namespace hexapod::dds
